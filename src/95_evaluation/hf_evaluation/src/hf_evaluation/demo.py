"""demo_run node: register the target, watch the run, write the demo report (demo.sh).

Private parameters: ~out (report folder), ~world (world name, for the map plot and obstacle
distances), ~registration_time (s), ~timeout (s wall for the walking phase), ~variant, ~condition."""
import json
import os
import sys
import traceback

import rospy

from hf_evaluation import report
from hf_evaluation.run_monitor import RunError, RunMonitor


class CameraGrab:
    """Keeps the latest raw image of each camera (rendered mode) for the report's cameras.png."""
    TOPICS = (('fisheye', 'fisheye/image_raw'), ('rgbd', 'rgbd/rgb/image_raw'))

    def __init__(self):
        from sensor_msgs.msg import Image
        self.latest = {}
        self.subs = [rospy.Subscriber(topic, Image, self._on, callback_args=cam, queue_size=1, buff_size=2 ** 22)
                     for cam, topic in self.TOPICS]

    def _on(self, msg, cam):
        self.latest[cam] = msg

    def save(self, path):
        """Write the cameras side by side; no file (and a warning) in sensor mode or on a bad image."""
        from hf_perception.image_convert import to_bgr
        cams = [c for c, _ in self.TOPICS if c in self.latest]
        if not cams:
            rospy.logwarn('demo_run: no camera images (sensor mode?): no cameras.png')
            return None
        try:
            imgs = [to_bgr(m.data, m.height, m.width, m.step, m.encoding, m.is_bigendian)
                    for m in (self.latest[c] for c in cams)]
            return report.write_camera_grab(path, imgs, ['%s t=%.1f s' % (c, self.latest[c].header.stamp.to_sec())
                                                         for c in cams])
        except Exception as err:  # the report must not fail for a picture
            rospy.logwarn('demo_run: cameras.png not written: %s', err)
            return None


def main():
    rospy.init_node('demo_run')
    out = rospy.get_param('~out', 'demo_output')
    world_name = rospy.get_param('~world', '')
    reg_time = float(rospy.get_param('~registration_time', 20.0))
    timeout = float(rospy.get_param('~timeout', 600.0))
    variant = rospy.get_param('~variant', 'ours')
    condition = rospy.get_param('~condition', 'courses')
    os.makedirs(out, exist_ok=True)
    world = None
    if world_name:
        try:
            from hf_sim.world import load_world
            world = load_world(world_name)
        except Exception as err:
            rospy.logwarn('demo_run: cannot load world %r for the map plot: %s', world_name, err)
    mon = RunMonitor(world, reg_time)
    grab = CameraGrab()
    status = {'ok': False}
    try:
        mon.register(timeout_wall=timeout)
        grab.save(os.path.join(out, 'cameras.png'))     # the target right after its turn, in both cameras
        m = mon.run(timeout)
        m.update(mon.registration_metrics())
        report.write_metrics(os.path.join(out, 'metrics.json'), m, variant, condition)
        report.plot_paths(os.path.join(out, 'paths.png'), mon.trace, world,
                          'robot, target and interferer paths (%s)' % (world_name or 'map'))
        report.plot_timeline(os.path.join(out, 'timeline.png'), mon.trace, 'state / camera / similarity')
        status = {'ok': True, 'metrics': {k: m[k] for k in ('avg_speed', 'avg_follow_dist', 'avg_obstacle_dist',
                                                               'min_obstacle_dist', 'min_obstacle_clearance',
                                                               'collisions', 'lost',
                                                               'wrong_person')}}
        status['metrics'].update({k: v for k, v in mon.registration_metrics().items()
                                  if k in ('registration_bins_covered', 'registration_face_samples',
                                           'registration_torso_samples')})
        print('\n[demo] report written to %s: metrics.json, paths.png, timeline.png, cameras.png' % out, flush=True)
        print('[demo] ' + json.dumps(status['metrics']), flush=True)
    except RunError as err:
        status = {'ok': False, 'error': str(err)}
        print('\n[demo] FAILED: %s' % err, file=sys.stderr, flush=True)
    except Exception as err:  # report, never hang
        status = {'ok': False, 'error': '%s: %s' % (type(err).__name__, err)}
        traceback.print_exc()
    if mon.trace and not status['ok']:
        try:
            report.plot_paths(os.path.join(out, 'paths.png'), mon.trace, world, 'partial run')
            report.plot_timeline(os.path.join(out, 'timeline.png'), mon.trace, 'partial run')
        except Exception:
            pass
    with open(os.path.join(out, 'status.json'), 'w') as f:
        json.dump(status, f, indent=2, default=float)
    rospy.signal_shutdown('demo finished')
    sys.exit(0 if status['ok'] else 1)
