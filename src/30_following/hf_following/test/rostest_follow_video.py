#!/usr/bin/env python3
"""rostest: follow_video.sh and the perception + tracking nodes claim the same target frames on a real video."""
import os
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import cv2
import numpy as np
import rospy
import rostest
from hf_msgs.msg import TargetState
from hf_common.geometry import iou
from hf_msgs.srv import LoadBank
from sensor_msgs.msg import Image
from std_msgs.msg import String

ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..', '..'))
SHARED = os.environ.get('HF_SHARED', os.path.join(ROOT, '..', 'shared'))
if not os.path.isdir(SHARED) and os.path.isdir('/work/shared'):
    SHARED = '/work/shared'           # a worktree beside the clone that holds ../shared
# PETS09-S3MF1 (7 frames/s, 768x576): with a saved bank and no track the target must be re-identified from
# scratch, which its target 4 is (41 of 65 frames with hf_torso_market_v1); TUD-Campus's crowded targets are not
VIDEO = os.path.join(SHARED, 'data', 'mot15_extra', 'PETS09-S3MF1', 'img1')
GT = os.path.join(SHARED, 'data', 'mot15_extra', 'PETS09-S3MF1', 'gt', 'gt.txt')
FPS, TARGET, REG_LAST = 7.0, 4, 42          # target 4 appears at frame 18: REG = its first 25 frames
TOLERANCE = 3          # frames the node and the CLI may disagree on (the need_embeddings topic races a frame)


def cli(*args):
    p = subprocess.run([os.path.join(ROOT, 'launch_scripts', 'follow_video.sh'), '--quiet'] + list(args),
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr[-2000:]
    return p.stderr


def _video_split(tmp):
    """The video's frames (number -> image), linked into tmp/reg (frames <= REG_LAST) and tmp/follow."""
    reg_dir, follow_dir = os.path.join(tmp, 'reg'), os.path.join(tmp, 'follow')
    os.makedirs(reg_dir)
    os.makedirs(follow_dir)
    frames = {}
    for name in sorted(os.listdir(VIDEO)):
        n = int(os.path.splitext(name)[0])
        frames[n] = cv2.imread(os.path.join(VIDEO, name))
        os.symlink(os.path.join(VIDEO, name), os.path.join(reg_dir if n <= REG_LAST else follow_dir, name))
    return frames, reg_dir, follow_dir


def _cli_claims(tmp, reg_dir, follow_dir):
    """follow_video registers on the target's ground-truth boxes of the first frames, then follows: (bank file,
    frame -> claimed box)."""
    reg = os.path.join(tmp, 'reg.txt')
    with open(GT) as f, open(reg, 'w') as out:
        for line in f:
            v = line.split(',')
            if int(float(v[1])) == TARGET and int(float(v[0])) <= REG_LAST and v[0].strip():
                out.write(line)
    bank = os.path.join(tmp, 'bank.npz')
    cli('--input', reg_dir, '--register', reg, '--out', os.path.join(tmp, 'reg_out.txt'), '--fps', str(FPS),
        '--save-bank', bank)
    cli_out = os.path.join(tmp, 'cli.txt')
    cli('--input', follow_dir, '--bank', bank, '--out', cli_out, '--fps', str(FPS))
    claims = {}
    for line in open(cli_out):
        v = line.split(',')
        claims[int(v[0])] = tuple(float(x) for x in v[2:6])
    return bank, claims


class FollowVideoVsNodes(unittest.TestCase):
    def test_same_claims(self):
        if not (os.path.isdir(VIDEO) and os.path.isfile(GT)):
            print('follow_video_vs_nodes: shared data absent (%s): skipped' % VIDEO)
            self.skipTest('shared data absent (%s): nothing to compare' % VIDEO)
        tmp = tempfile.mkdtemp(prefix='follow_video_rostest_')
        frames, reg_dir, follow_dir = _video_split(tmp)
        n = max(frames)
        self.assertGreater(n, REG_LAST + 20)
        bank, cli_claims = _cli_claims(tmp, reg_dir, follow_dir)
        self.assertGreaterEqual(len(cli_claims), 5, 'follow_video claims too few frames to compare')
        states = self._node_states(frames, bank, n)
        node_claims = {k: (s.bbox.x, s.bbox.y, s.bbox.width, s.bbox.height) for k, s in states.items()
                       if s.state == TargetState.TRACKING}
        only_cli = sorted(set(cli_claims) - set(node_claims))
        only_node = sorted(set(node_claims) - set(cli_claims))
        print('follow_video claims %d frames, the nodes %d; only follow_video: %s; only the nodes: %s'
              % (len(cli_claims), len(node_claims), only_cli, only_node))
        self.assertLessEqual(len(only_cli) + len(only_node), TOLERANCE)
        for k in set(cli_claims) & set(node_claims):
            self.assertGreater(iou(cli_claims[k], node_claims[k]), 0.9, 'frame %d: different boxes' % k)

    def _node_states(self, frames, bank, n):
        """The nodes, frame by frame (each frame waits for the tracker's answer to the one before): frame ->
        tracking/target."""
        rospy.init_node('follow_video_tester')
        states, lock, got = {}, threading.Lock(), threading.Event()

        def on_target(m):
            with lock:
                states[round(m.header.stamp.to_sec() * FPS)] = m
            got.set()
        rospy.Subscriber('tracking/target', TargetState, on_target)
        active = rospy.Publisher('following/active_camera', String, queue_size=1, latch=True)
        pub = rospy.Publisher('rgbd/rgb/image_raw', Image, queue_size=1)
        active.publish(String('rgbd'))
        rospy.wait_for_service('tracking/load_bank', 60)
        res = rospy.ServiceProxy('tracking/load_bank', LoadBank)(bank)
        self.assertTrue(res.success, res.message)
        deadline = time.time() + 60
        while pub.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.1)
        time.sleep(1.0)                      # latched active camera reaches both nodes
        for k in range(REG_LAST + 1, n + 1):
            img = frames[k]
            m = Image(height=img.shape[0], width=img.shape[1], encoding='bgr8', is_bigendian=0,
                      step=img.shape[1] * 3, data=img.tobytes())
            m.header.stamp = rospy.Time.from_sec(k / FPS)
            m.header.frame_id = 'video'
            for attempt in range(3):         # a frame lost while a node is still connecting: send it again
                got.clear()
                pub.publish(m)
                t_end = time.time() + 20
                while time.time() < t_end:
                    with lock:
                        if k in states:
                            break
                    got.wait(0.2)
                with lock:
                    if k in states:
                        break
            with lock:
                self.assertIn(k, states, 'no tracking/target for frame %d' % k)
            time.sleep(0.15)                 # tracking/need_embeddings reaches perception before the next frame
        return states


if __name__ == '__main__':
    rostest.rosrun('hf_following', 'follow_video_vs_nodes', FollowVideoVsNodes, sys.argv)
