#!/usr/bin/env python3
"""Node-level rate benchmark: feed perception_node (rgbd) a 640x480 stream of two people (skimage astronaut +
matplotlib grace_hopper, shipped by packages) with depth at --rate Hz for --seconds, with
tracking/need_embeddings true, and report input / published / embedding frame rates and the age of each
PersonArray when it arrives (receive time - image stamp). Starts its own roscore on a random port and stops
everything it started. Needs the built workspace and the prepared models; no shared data.
    perception_node_rate.py [--rate 15] [--seconds 10] [--need 1]
"""
import argparse
import os
import random
import signal
import subprocess
import sys
import time

import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--rate', type=float, default=15.0)
    ap.add_argument('--seconds', type=float, default=10.0)
    ap.add_argument('--need', type=int, default=1, help='tracking/need_embeddings value')
    args = ap.parse_args()
    port = random.randint(20000, 40000)
    env = dict(os.environ, ROS_MASTER_URI='http://localhost:%d' % port)
    os.environ['ROS_MASTER_URI'] = env['ROS_MASTER_URI']
    procs = []
    try:
        procs.append(subprocess.Popen(['roscore', '-p', str(port)], env=env, stdout=subprocess.DEVNULL,
                                      stderr=subprocess.DEVNULL, start_new_session=True))
        time.sleep(3.0)
        root = os.environ.get('HF_ROOT', os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..')))
        node = os.path.join(root, 'devel', 'lib', 'hf_perception', 'perception_node')
        if not os.path.isfile(node):
            print('perception_node_rate: %s not built (catkin build hf_perception)' % node)
            return 1
        procs.append(subprocess.Popen([node, '_camera:=rgbd',
                                       '__name:=perception_rgbd'], env=env, stdout=subprocess.DEVNULL,
                                      stderr=subprocess.DEVNULL, start_new_session=True))
        import cv2
        import rospy
        from hf_msgs.msg import PersonArray
        from sensor_msgs.msg import CameraInfo, Image
        from std_msgs.msg import Bool
        sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
        from perception_latency import make_frame
        rospy.init_node('perception_rate_bench', disable_signals=True)
        got = []
        rospy.Subscriber('perception/rgbd/persons', PersonArray,
                         lambda m: got.append((time.time(), m.header.stamp.to_sec(), m.embeddings_computed,
                                               len(m.persons))), queue_size=100)
        need = rospy.Publisher('tracking/need_embeddings', Bool, queue_size=1, latch=True)
        pub_img = rospy.Publisher('rgbd/rgb/image_raw', Image, queue_size=1)
        pub_depth = rospy.Publisher('rgbd/depth/image_raw', Image, queue_size=1)
        pub_info = rospy.Publisher('rgbd/rgb/camera_info', CameraInfo, queue_size=1)
        need.publish(Bool(bool(args.need)))
        frame = make_frame()
        depth = np.full((480, 640), 2.5, np.float32)

        def img(arr, enc, stamp):
            m = Image(height=arr.shape[0], width=arr.shape[1], encoding=enc, is_bigendian=0,
                      step=int(arr.strides[0]), data=arr.tobytes())
            m.header.stamp, m.header.frame_id = stamp, 'rgbd_optical_frame'
            return m
        info = CameraInfo(width=640, height=480, distortion_model='plumb_bob', D=[0.0] * 5,
                          K=[457.0, 0, 320, 0, 457.0, 240, 0, 0, 1])
        # warm up until the node answers (model loading)
        deadline = time.time() + 60
        while not got and time.time() < deadline:
            s = rospy.Time.now()
            info.header.stamp = s
            pub_info.publish(info)
            pub_depth.publish(img(depth, '32FC1', s))
            pub_img.publish(img(frame, 'bgr8', s))
            time.sleep(0.3)
        if not got:
            print('perception_node_rate: the node did not answer within 60 s')
            return 1
        time.sleep(1.0)
        del got[:]
        sent, t0 = 0, time.time()
        period = 1.0 / args.rate
        while time.time() - t0 < args.seconds:
            s = rospy.Time.now()
            info.header.stamp = s
            pub_info.publish(info)
            pub_depth.publish(img(depth, '32FC1', s))
            pub_img.publish(img(frame, 'bgr8', s))
            sent += 1
            time.sleep(max(0.0, t0 + sent * period - time.time()))
        time.sleep(1.0)
        dur = time.time() - t0 - 1.0
        ages = np.array([r - s for r, s, _, _ in got]) * 1000 if got else np.zeros(1)
        print('perception_node_rate: load average %s' % ' '.join('%.2f' % v for v in os.getloadavg()))
        print('perception_node_rate: input %.1f Hz for %.0f s, need_embeddings %s: published %.1f Hz (%d of %d '
              'frames), with embeddings %.1f Hz, persons per frame %s, age on arrival median %.0f ms, 90th %.0f ms'
              % (sent / dur, dur, bool(args.need), len(got) / dur, len(got), sent,
                 sum(1 for g in got if g[2]) / dur, sorted(set(g[3] for g in got)),
                 float(np.median(ages)), float(np.percentile(ages, 90))))
        return 0
    finally:
        for p in reversed(procs):
            try:
                os.killpg(p.pid, signal.SIGINT)
                p.wait(timeout=10)
            except Exception:
                try:
                    os.killpg(p.pid, signal.SIGKILL)
                except Exception:
                    pass


if __name__ == '__main__':
    sys.exit(main())
