"""cfg/CameraSwitch.cfg offers keys of the controller's schema with the same types and defaults."""
from hf_common.dynamic_params import cfg_drift, cfg_parameters
from hf_following.cfg import CameraSwitchConfig
from hf_following.controller import SCHEMA


def test_camera_switch_cfg_matches_the_schema():
    assert cfg_drift(CameraSwitchConfig, SCHEMA) == []
    names = {p[0] for p in cfg_parameters(CameraSwitchConfig)}
    assert names == {'switch_to_rgbd_box_fraction', 'switch_to_fisheye_distance', 'switch_to_rgbd_min_distance',
                     'rgbd_fov_margin_deg', 'min_dwell_time'}
