"""The bring-up launch files parse (every include, arg and eval resolves) and start the expected nodes,
without starting anything (roslaunch's own loader, no master)."""
import os

import pytest

roslaunch = pytest.importorskip('roslaunch')
import rospkg  # noqa: E402

BRINGUP = rospkg.RosPack().get_path('hf_bringup')


def nodes_of(name, args=()):
    path = os.path.join(BRINGUP, 'launch', name)
    cfg = roslaunch.config.load_config_default([(path, list(args))] if args else [path], None, verbose=False)
    return {(n.package, n.type, n.name) for n in cfg.nodes}, cfg


def types(nodes):
    return {t for _, t, _ in nodes}


def test_stack_sensor_mode_has_no_perception():
    nodes, _ = nodes_of('stack.launch', ['sensor_mode:=true'])
    pk = {p for p, _, _ in nodes}
    assert {'hf_tracking', 'hf_following', 'hf_visual_servo', 'hf_obstacle_map', 'hf_local_planner'} <= pk
    assert 'hf_perception' not in pk


def test_stack_with_perception_and_ablation_params():
    nodes, cfg = nodes_of('stack.launch', ['action_mode:=servo_only'])
    assert 'hf_perception' in {p for p, _, _ in nodes}
    assert cfg.params['/following_node/action_mode'].value == 'servo_only'


def test_follow_launch_static_tfs_and_remaps():
    nodes, cfg = nodes_of('follow.launch', ['fisheye_ns:=/cam', 'bank_file:=/tmp/b.npz'])
    assert 'sensor_static_tfs' in types(nodes)
    remaps = {(n.name, tuple(r)) for n in cfg.nodes for r in n.remap_args}
    assert ('perception_fisheye', ('fisheye/image_raw', '/cam/image_raw')) in remaps
    assert ('visual_servo', ('fisheye/camera_info', '/cam/camera_info')) in remaps


@pytest.mark.parametrize('stack', ['true', 'false'])
def test_replay_launch(stack):
    nodes, cfg = nodes_of('replay.launch', ['bag:=/tmp/x.bag', 'stack:=' + stack, 'rviz:=false'])
    # one clock: rosbag play --clock of the sensor topics (no /clock among them), or play_bag (every topic but
    # a /clock recorded in the bag)
    assert 'check_bag' in types(nodes) and ('play' if stack == 'true' else 'play_bag') in types(nodes)
    play = [n for n in cfg.nodes if n.type in ('play', 'play_bag')]
    assert len(play) == 1
    if stack == 'true':
        assert '--clock' in play[0].args and '/clock' not in play[0].args.split('--topics')[1].split()
    assert ('following_node' in types(nodes)) == (stack == 'true')
