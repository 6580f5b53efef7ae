"""play_bag BAG [rosbag play options]: `rosbag play --clock` of every topic of BAG except /clock.

rosbag's --clock publishes /clock from the bag's message times; a bag that also holds a recorded /clock
(demo bags before the replay fix, or any `rosbag record -a` of a simulation) would then play two clocks that
disagree by up to a publishing period, time jumps back several times a second and rviz clears its TF buffer
("Detected jump back in time"). rosbag play has no option to leave a topic out, so this lists the bag's
topics and passes all others to --topics."""
import os
import sys

CLOCK = '/clock'


def play_topics(topics):
    """The topics to play: all but /clock (with or without the leading slash)."""
    return sorted(t for t in topics if '/' + t.lstrip('/') != CLOCK)


def rosbag_play_args(bag, topics, options):
    return ['rosbag', 'play', '--clock'] + list(options) + [bag, '--topics'] + play_topics(topics)


def main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    argv = [a for a in argv if not a.startswith('__')]      # roslaunch's __name:= / __log:=
    if not argv or argv[0] in ('-h', '--help'):
        print(__doc__)
        return 0 if argv else 2
    bag, options = argv[0], argv[1:]
    try:
        import rosbag
        with rosbag.Bag(bag) as b:
            topics = list(b.get_type_and_topic_info().topics)
    except Exception as err:  # missing file, not a bag, truncated: say so
        print('play_bag: cannot read bag %r: %s' % (bag, err), file=sys.stderr)
        return 2
    if not play_topics(topics):
        print('play_bag: %s holds nothing but %s' % (bag, CLOCK), file=sys.stderr)
        return 2
    args = rosbag_play_args(bag, topics, options)
    os.execvp(args[0], args)
    return 1  # not reached
