"""Plots and JSON of one run (demo report, closed-loop test): paths over the map, timeline."""
import json
import math
import os

from hf_evaluation import metrics as M


def write_metrics(path, trial, variant='ours', condition='courses'):
    """metrics.json: the results.json cell of this single run (same names) plus the trial details."""
    cell = M.aggregate([trial])
    out = {variant: {condition: cell}, 'details': {k: v for k, v in trial.items() if k != 'trace'}}
    with open(path, 'w') as f:
        json.dump(out, f, indent=2, sort_keys=True, default=float)
    return out


def plot_paths(path, trace, world=None, title=''):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 7))
    if world is not None:
        for o in world.obstacles:
            poly = o.polygon()
            ax.fill(poly[:, 0], poly[:, 1], color='0.6' if o.kind != 'wall' else '0.3', zorder=1)
        xmin, ymin, xmax, ymax = world.bounds
        ax.set_xlim(xmin - 0.5, xmax + 0.5)
        ax.set_ylim(ymin - 0.5, ymax + 0.5)
    if trace:
        rx = [s['robot'][0] for s in trace]
        ry = [s['robot'][1] for s in trace]
        ax.plot([s['target'][0] for s in trace], [s['target'][1] for s in trace], 'g-', lw=2, label='target')
        n_int = max(len(s['interferers']) for s in trace)
        for k in range(n_int):
            pts = [s['interferers'][k] for s in trace if len(s['interferers']) > k]
            ax.plot([p[0] for p in pts], [p[1] for p in pts], 'r--', lw=1.5,
                    label='interferer' if k == 0 else None)
        ax.plot(rx, ry, 'b-', lw=2, label='robot')
        ax.plot(rx[0], ry[0], 'bo')
        ax.plot(rx[-1], ry[-1], 'bs')
    ax.set_aspect('equal')
    ax.legend(loc='best')
    ax.set_title(title or 'paths over the map (map frame)')
    ax.set_xlabel('x (m)')
    ax.set_ylabel('y (m)')
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def plot_timeline(path, trace, title=''):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    from hf_common import types as T
    fig, axes = plt.subplots(4, 1, figsize=(11, 8), sharex=True)
    t = [s['t'] for s in trace]
    states = list(T.STATE_NAMES) + ['none']
    modes = list(T.FOLLOW_MODE_NAMES)
    axes[0].step(t, [states.index(s['state']) if s['state'] in states else len(states) - 1 for s in trace],
                 where='post')
    axes[0].set_yticks(range(len(states)))
    axes[0].set_yticklabels(states, fontsize=7)
    axes[0].set_ylabel('tracking')
    axes[1].step(t, [modes.index(s['mode']) for s in trace], where='post', color='purple')
    axes[1].step(t, [0.5 * (s['camera'] == 'rgbd') + 6.2 for s in trace], where='post', color='orange')
    axes[1].set_yticks(list(range(len(modes))) + [6.2, 6.7])
    axes[1].set_yticklabels(modes + ['fisheye', 'rgbd'], fontsize=7)
    axes[1].set_ylabel('following / camera')
    axes[2].plot(t, [s['face'] for s in trace], '.', ms=3, label='face sim.')
    axes[2].plot(t, [s['torso'] for s in trace], '.', ms=3, label='torso sim.')
    axes[2].set_ylabel('similarity')
    axes[2].legend(fontsize=7)
    d = [math.hypot(s['target'][0] - s['robot'][0], s['target'][1] - s['robot'][1]) for s in trace]
    axes[3].plot(t, d, label='robot-target distance (m)')
    axes[3].plot(t, [s['v'] for s in trace], label='commanded v (m/s)')
    axes[3].legend(fontsize=7)
    axes[3].set_xlabel('time (s)')
    fig.suptitle(title or 'timeline')
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def write_camera_grab(path, images, labels=None):
    """One PNG of the cameras side by side (images: list of HxWx3 BGR uint8, scaled to the tallest one's
    height), each labelled (demo report: what the robot's cameras saw, e.g. at the end of the registration)."""
    import cv2
    import numpy as np
    images = [np.asarray(im) for im in images if im is not None]
    if not images:
        return None
    h = max(im.shape[0] for im in images)
    tiles = []
    for k, im in enumerate(images):
        if im.ndim != 3 or im.shape[2] != 3:
            raise ValueError('write_camera_grab: image %d is not HxWx3 BGR' % k)
        if im.shape[0] != h:
            im = cv2.resize(im, (int(round(im.shape[1] * h / float(im.shape[0]))), h))
        im = np.ascontiguousarray(im, np.uint8).copy()
        if labels and k < len(labels):
            cv2.putText(im, labels[k], (8, 22), cv2.FONT_HERSHEY_SIMPLEX, 0.7, (255, 255, 255), 2)
        tiles.append(im)
    out = np.concatenate(tiles, axis=1)
    cv2.imwrite(path, out)
    return out.shape
