"""hf_local_planner: SAFER-style local planner.

The planner itself is C++ (`hf_local_planner.planner_core`, a pybind11 module built by catkin into
the devel space); `robot_params()` reads the limits and the footprint from hf_bringup's robot.yaml.
"""
import os

import yaml


def robot_params(robot_yaml=None):
    """Planner parameters (max_v, ..., footprint_radius) from hf_bringup/config/robot.yaml."""
    if robot_yaml is None:
        here = os.path.dirname(os.path.abspath(__file__))
        # src/40_safety/hf_local_planner/src/hf_local_planner -> src/99_bringup/hf_bringup/config
        robot_yaml = os.path.join(here, '..', '..', '..', '..', '99_bringup', 'hf_bringup', 'config', 'robot.yaml')
        if not os.path.exists(robot_yaml):
            try:
                import rospkg
                robot_yaml = os.path.join(rospkg.RosPack().get_path('hf_bringup'), 'config', 'robot.yaml')
            except Exception as err:  # pragma: no cover - only without the source tree and ROS
                raise FileNotFoundError('robot.yaml not found: %s' % err)
    with open(robot_yaml) as f:
        robot = yaml.safe_load(f)['robot']
    limits = robot['limits']
    out = {k: float(limits[k]) for k in ('max_v', 'min_v', 'max_omega', 'max_acc', 'max_dec', 'max_alpha')}
    out['footprint_radius'] = float(robot['footprint_radius'])
    return out
