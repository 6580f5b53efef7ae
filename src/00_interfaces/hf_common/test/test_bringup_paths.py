import os

import pytest

pytest.importorskip('rospkg')   # the py38 stage's venv has no ROS: the lookup is tested in the main pytest stage

from hf_common.bringup_paths import bringup_config, bringup_config_dir


def test_robot_yaml_is_found_through_the_package_path():
    import rospkg
    path = bringup_config('robot.yaml')
    assert os.path.dirname(path) == os.path.join(rospkg.RosPack().get_path('hf_bringup'), 'config')
    assert os.path.isfile(path)


def test_a_missing_config_file_is_named():
    with pytest.raises(FileNotFoundError, match='no_such_node.yaml'):
        bringup_config('no_such_node.yaml')


def test_without_hf_bringup_on_the_package_path_the_error_says_what_to_source(monkeypatch):
    import rospkg

    def not_found(self, name):
        raise rospkg.ResourceNotFound(name)
    monkeypatch.setattr(rospkg.RosPack, 'get_path', not_found)
    bringup_config_dir.cache_clear()
    try:
        with pytest.raises(FileNotFoundError, match='env.bash'):
            bringup_config_dir()
    finally:
        bringup_config_dir.cache_clear()
