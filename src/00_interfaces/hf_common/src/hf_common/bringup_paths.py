"""Files of hf_bringup's config folder, found through the ROS package path.

One home for the lookup: the simulator, the planner's Python bindings, follow_video and the evaluation all
read robot.yaml and the node configs from the same installed (or devel-space) hf_bringup, so a robot whose
bringup is overlaid in another workspace is found the same way roslaunch finds it; no code climbs folders.
"""
import functools
import os


@functools.lru_cache(maxsize=None)
def bringup_config_dir():
    """hf_bringup/config of the package that ROS_PACKAGE_PATH names (source launch_scripts/env.bash)."""
    import rospkg
    try:
        return os.path.join(rospkg.RosPack().get_path('hf_bringup'), 'config')
    except rospkg.ResourceNotFound as err:
        raise FileNotFoundError('package hf_bringup not found on ROS_PACKAGE_PATH (%s): source '
                                'launch_scripts/env.bash' % err)


def bringup_config(name):
    """Path of hf_bringup/config/NAME; FileNotFoundError naming it when the package lacks that file."""
    path = os.path.join(bringup_config_dir(), name)
    if not os.path.isfile(path):
        raise FileNotFoundError('%s: no such file in hf_bringup/config' % path)
    return path
