#!/usr/bin/env python3
"""Per-stage latency of hf_perception at 640x480 on this machine (onnxruntime, `threads` intra-op threads).

The frame is built from images that packages ship (skimage's astronaut and matplotlib's grace_hopper.jpg, two
people side by side, 640x480), so this benchmark needs no shared data. For each pose input size: detection +
pose path (letterbox, YOLO11n-pose, decode/NMS, pose boxes) and the full path (+ RetinaFace on the face
crops, 2 dlib face embeddings, 2 hf_torso_v1 embeddings); median ms and the frames/s that follow.
    perception_latency.py [--sizes 320,416,480,640] [--n 40] [--threads 2]
Other processes on the machine slow it down: the load average is printed with the figures.
"""
import argparse
import os
import sys
import time

import numpy as np


def make_frame():
    import cv2
    import matplotlib.cbook as cbook
    import skimage.data
    a = skimage.data.astronaut()[..., ::-1]
    g = cv2.imread(cbook.get_sample_data('grace_hopper.jpg', asfileobj=False))
    frame = np.full((480, 640, 3), 100, np.uint8)
    frame[80:480, 0:320] = cv2.resize(a, (320, 400))
    frame[80:480, 320:640] = cv2.resize(g, (320, 400))
    return frame


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--sizes', default='320,416,480,640')
    ap.add_argument('--n', type=int, default=40)
    ap.add_argument('--threads', type=int, default=2)
    args = ap.parse_args()
    from hf_perception.pipeline import PerceptionPipeline
    frame = make_frame()
    print('perception_latency: 640x480 frame with 2 people, %d threads, %d cores, load average %s'
          % (args.threads, os.cpu_count(), ' '.join('%.2f' % v for v in os.getloadavg())))
    print('per input size: detection+pose path | full path (2 faces + 2 torsos); wall-clock median and best of '
          'n frames (best ~ the machine without the other processes), process CPU time per frame; '
          'stages: detect / face det / face emb / torso emb (ms, best)')
    for size in [int(s) for s in args.sizes.split(',')]:
        pipe = PerceptionPipeline({'pose_input_size': size, 'threads': args.threads})
        for _ in range(3):
            pipe.process(frame, compute_embeddings=True)
        det, det_cpu = [], []
        for _ in range(args.n):
            t, c = time.perf_counter(), time.process_time()
            pipe.process(frame, compute_embeddings=False)
            det.append(time.perf_counter() - t)
            det_cpu.append(time.process_time() - c)
        full, full_cpu, stages, nper, nface = [], [], [], [], []
        for _ in range(args.n):
            t, c = time.perf_counter(), time.process_time()
            f = pipe.process(frame, compute_embeddings=True)
            full.append(time.perf_counter() - t)
            full_cpu.append(time.process_time() - c)
            tm = pipe.timings
            stages.append([tm.get(k, 0.0) for k in ('detect', 'face_detect', 'face_embed', 'torso_embed')])
            nper.append(len(f.persons))
            nface.append(sum(p.face_embedding is not None for p in f.persons))
        d, fu = float(np.median(det)), float(np.median(full))
        st = np.min(np.array(stages), axis=0) * 1000
        print('%-6d median %6.1f ms (%5.1f fps), best %5.1f ms (%5.1f fps), cpu %5.1f ms | full: median %6.1f ms '
              '(%5.1f fps), best %6.1f ms (%5.1f fps), cpu %5.1f ms; best stages %.1f / %.1f / %.1f / %.1f '
              '[persons %d, faces %d]'
              % (size, d * 1000, 1 / d, min(det) * 1000, 1 / min(det), np.median(det_cpu) * 1000,
                 fu * 1000, 1 / fu, min(full) * 1000, 1 / min(full), np.median(full_cpu) * 1000, *st, min(nper),
                 min(nface)))
    print('perception_latency: load average after %s' % ' '.join('%.2f' % v for v in os.getloadavg()))
    return 0


if __name__ == '__main__':
    sys.exit(main())
