"""check_bag BAG --for stack|sensor|visualise: say clearly which needed topics a bag lacks.

As a node (replay.launch) it stays alive when the bag is fine and exits non-zero otherwise, so a
required="true" launch stops with the message instead of replaying into a silent stack."""
import argparse
import sys

NEEDED = {
    'stack': ['fisheye/image_raw', 'fisheye/camera_info', 'rgbd/rgb/image_raw', 'rgbd/rgb/camera_info',
              'rgbd/depth/image_raw', 'lidar/points', 'odom'],
    'sensor': ['perception/fisheye/persons', 'perception/rgbd/persons', 'lidar/points', 'odom'],
    'visualise': ['tracking/target', 'following/state'],
}


def _norm(t):
    return t.lstrip('/')


def missing_topics(topics, purpose):
    have = {_norm(t) for t in topics}
    return [t for t in NEEDED[purpose] if _norm(t) not in have]


def main(argv=None):
    ap = argparse.ArgumentParser(prog='check_bag')
    ap.add_argument('bag')
    ap.add_argument('--for', dest='purpose', choices=sorted(NEEDED), default='stack')
    ap.add_argument('--once', action='store_true', help='exit after checking (no ROS node)')
    args, _ = ap.parse_known_args(argv)
    try:
        import rosbag
        with rosbag.Bag(args.bag) as bag:
            topics = list(bag.get_type_and_topic_info().topics)
    except Exception as err:  # missing file, not a bag, truncated: say so
        print('check_bag: cannot read bag %r: %s' % (args.bag, err), file=sys.stderr)
        return 1
    miss = missing_topics(topics, args.purpose)
    if miss:
        print('check_bag: %s lacks topic(s) needed to %s: %s (it has: %s)' % (
            args.bag, 'replay through the stack' if args.purpose != 'visualise' else 'visualise',
            ', '.join(miss), ', '.join(sorted(topics)) or 'nothing'), file=sys.stderr)
        return 1
    print('check_bag: %s has every topic needed (%s)' % (args.bag, args.purpose))
    if not args.once:
        import rospy
        rospy.init_node('check_bag', anonymous=True)
        rospy.spin()
    return 0
