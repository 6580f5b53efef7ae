import numpy as np
import pytest

from hf_perception.image_convert import ImageFormatError, to_bgr, to_depth_m


def _img():
    rng = np.random.default_rng(0)
    return rng.integers(0, 255, (6, 5, 3), dtype=np.uint8)


def test_colour_encodings():
    bgr = _img()
    assert np.array_equal(to_bgr(bgr.tobytes(), 6, 5, 15, 'bgr8'), bgr)
    assert np.array_equal(to_bgr(bgr[..., ::-1].tobytes(), 6, 5, 15, 'rgb8'), bgr)
    bgra = np.dstack([bgr, np.full((6, 5), 7, np.uint8)])
    assert np.array_equal(to_bgr(bgra.tobytes(), 6, 5, 20, 'bgra8'), bgr)
    rgba = np.dstack([bgr[..., ::-1], np.full((6, 5), 7, np.uint8)])
    assert np.array_equal(to_bgr(rgba.tobytes(), 6, 5, 20, 'rgba8'), bgr)
    mono = bgr[..., 0].copy()
    out = to_bgr(mono.tobytes(), 6, 5, 5, 'mono8')
    assert out.shape == (6, 5, 3) and np.array_equal(out[..., 1], mono)


def test_row_padding_is_skipped():
    bgr = _img()
    padded = np.zeros((6, 16), np.uint8)
    padded[:, :15] = bgr.reshape(6, 15)
    assert np.array_equal(to_bgr(padded.tobytes(), 6, 5, 16, 'bgr8'), bgr)


def test_bad_images_raise_clear_errors():
    with pytest.raises(ImageFormatError, match='unsupported colour encoding'):
        to_bgr(b'\0' * 100, 5, 5, 20, 'yuv422')
    with pytest.raises(ImageFormatError, match='empty'):
        to_bgr(b'', 0, 0, 0, 'bgr8')
    with pytest.raises(ImageFormatError, match='bytes'):
        to_bgr(b'\0' * 10, 5, 5, 15, 'bgr8')
    with pytest.raises(ImageFormatError, match='depth'):
        to_depth_m(b'\0' * 100, 5, 5, 20, 'rgb8')


def test_depth_encodings():
    mm = np.array([[0, 1000], [2500, 65535]], np.uint16)
    d = to_depth_m(mm.tobytes(), 2, 2, 4, '16UC1')
    assert np.isnan(d[0, 0]) and d[0, 1] == pytest.approx(1.0) and d[1, 0] == pytest.approx(2.5)
    m = np.array([[0.0, 1.5], [np.nan, -1.0]], np.float32)
    d = to_depth_m(m.tobytes(), 2, 2, 8, '32FC1')
    assert np.isnan(d[0, 0]) and d[0, 1] == pytest.approx(1.5) and np.isnan(d[1, 0]) and np.isnan(d[1, 1])
    big = np.array([[1.25]], '>f4')
    assert to_depth_m(big.tobytes(), 1, 1, 4, '32FC1', is_bigendian=True)[0, 0] == pytest.approx(1.25)
