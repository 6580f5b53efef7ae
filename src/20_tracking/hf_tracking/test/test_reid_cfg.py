"""cfg/Reid.cfg and cfg/ReidThresholds.cfg offer keys of the tracker's schema (and its default cosine thresholds)
with the same types and defaults."""
from hf_common.dynamic_params import cfg_drift, cfg_parameters
from hf_common.params import Param
from hf_tracking.cfg import ReidConfig, ReidThresholdsConfig
from hf_tracking.target_tracker import DEFAULT_THRESHOLDS, SCHEMA


def test_reid_cfg_matches_the_schema():
    assert cfg_drift(ReidConfig, SCHEMA) == []


def test_threshold_cfg_has_every_default_model():
    schema = {k: Param(v, float, '', lambda x: -1.0 <= x <= 1.0) for k, v in DEFAULT_THRESHOLDS.items()}
    assert cfg_drift(ReidThresholdsConfig, schema) == []
    assert {p[0] for p in cfg_parameters(ReidThresholdsConfig)} == set(DEFAULT_THRESHOLDS)
