"""hf_local_planner: SAFER-style local planner.

The planner itself is C++ (`hf_local_planner.planner_core`, a pybind11 module built by catkin into
the devel space); `robot_params()` reads the limits and the footprint from hf_bringup's robot.yaml.
"""
import yaml


def robot_params(robot_yaml=None):
    """Planner parameters (max_v, ..., footprint_radius) from hf_bringup/config/robot.yaml."""
    if robot_yaml is None:
        from hf_common.bringup_paths import bringup_config
        robot_yaml = bringup_config('robot.yaml')
    with open(robot_yaml) as f:
        robot = yaml.safe_load(f)['robot']
    limits = robot['limits']
    out = {k: float(limits[k]) for k in ('max_v', 'min_v', 'max_omega', 'max_acc', 'max_dec', 'max_alpha')}
    out['footprint_radius'] = float(robot['footprint_radius'])
    return out
