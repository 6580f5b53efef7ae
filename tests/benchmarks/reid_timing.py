#!/usr/bin/env python3
"""Timing of hf_tracking's registration and re-id (generated data, no shared data needed).

* registration of a 20 s turn at 15 Hz with embeddings on every frame: per-frame update time and the time of
  the finishing frame (random 100 + 100 subset, bank means);
* a re-id frame over 10 candidates with embeddings (target lost): per-frame update time;
* a plain tracking frame (10 people, no embeddings).
Issue goal: each well under one camera frame (33 ms).
"""
import os
import sys
import time

os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')   # see mot15.py

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'src', '20_tracking',
                                'hf_tracking', 'test'))
import synthetic as S  # noqa: E402
from hf_tracking.target_tracker import TargetTracker  # noqa: E402


def main():
    rng = np.random.default_rng(0)
    tgt = S.Identity(rng)
    C = S.camera_to_base()
    tt = TargetTracker({'registration_min_per_bin': 10 ** 6})   # never finishes early: a full 20 s turn
    tt.start_registration(20.0, 100, 100, 'fisheye')
    n = 20 * 15 + 1
    frames = []
    for k in range(n + 2):
        yaw = ((360.0 * k / n + 180) % 360) - 180
        frames.append(S.frame(k / 15.0, [S.person(tgt, 320, 300, yaw, rng=rng)]))
    times = []
    for f in frames:
        t0 = time.perf_counter()
        tt.update(f, C)
        times.append(time.perf_counter() - t0)
        if tt.registration_result() is not None:
            break
    res = tt.registration_result()
    print('(bins made unreachable so the whole 20 s is collected)')
    print('registration, 20 s turn at 15 Hz: %d frames, per frame median %.2f ms, max %.2f ms, finishing frame '
          '%.2f ms; %s (%d face + %d torso kept)' % (len(times), 1e3 * np.median(times), 1e3 * max(times),
                                                      1e3 * times[-1], res.message, res.face_samples,
                                                      res.torso_samples))
    t = frames[len(times)].stamp
    others = [S.Identity(rng) for _ in range(10)]
    reid, plain = [], []
    for k in range(60):
        t += 1 / 15.0
        e = k % 2 == 0
        f = S.frame(t, [S.person(o, 30 + 60 * i, 200, 0, emb=e, rng=rng) for i, o in enumerate(others)], emb=e)
        t0 = time.perf_counter()
        tt.update(f, C)
        (reid if e else plain).append(time.perf_counter() - t0)
    print('re-id frame over 10 candidates (target absent): median %.2f ms, max %.2f ms'
          % (1e3 * np.median(reid), 1e3 * max(reid)))
    print('tracking frame with 10 people, no embeddings:     median %.2f ms, max %.2f ms'
          % (1e3 * np.median(plain), 1e3 * max(plain)))
    return 0


if __name__ == '__main__':
    sys.exit(main())
