"""The bag tools of demo.sh / replay.launch: check_bag names what a bag lacks, play_bag replays it on sim time."""


def test_check_bag_names_missing_topics():
    from hf_following.check_bag import missing_topics
    assert missing_topics(['/tracking/target', '/following/state'], 'visualise') == []
    miss = missing_topics(['/odom', '/lidar/points', '/fisheye/image_raw'], 'stack')
    assert 'rgbd/depth/image_raw' in miss and 'odom' not in miss


def test_play_bag_leaves_out_the_recorded_clock():
    from hf_following.play_bag import main, play_topics, rosbag_play_args
    assert play_topics(['/tf', '/clock', 'clock', '/odom', '/sim/clock']) == ['/odom', '/sim/clock', '/tf']
    args = rosbag_play_args('/b.bag', ['/clock', '/tf'], ['--rate', '2'])
    assert args == ['rosbag', 'play', '--clock', '--rate', '2', '/b.bag', '--topics', '/tf']
    assert main(['/nonexistent/run.bag']) == 2
