"""Shared fixtures: model folder (prepared from the installed pip packages when $HF_MODEL_DIR lacks it) and
real images that packages ship (skimage's astronaut, matplotlib's grace_hopper.jpg)."""
import os

import cv2
import numpy as np
import pytest

from hf_perception.prepare_models import SOURCES, prepare


@pytest.fixture(scope='session')
def model_dir(tmp_path_factory):
    d = os.environ.get('HF_MODEL_DIR', '')
    if d and all(os.path.isfile(os.path.join(d, n)) for n in SOURCES):
        return d
    d = str(tmp_path_factory.mktemp('models'))
    prepare(d, log=lambda *a: None)
    return d


@pytest.fixture(scope='session')
def astronaut():
    import skimage.data
    return np.ascontiguousarray(skimage.data.astronaut()[..., ::-1])   # BGR


@pytest.fixture(scope='session')
def grace_hopper():
    import matplotlib.cbook as cbook
    img = cv2.imread(cbook.get_sample_data('grace_hopper.jpg', asfileobj=False))
    assert img is not None
    return img


@pytest.fixture(scope='session')
def pipeline(model_dir):
    from hf_perception.pipeline import PerceptionPipeline
    return PerceptionPipeline({'model_dir': model_dir})
