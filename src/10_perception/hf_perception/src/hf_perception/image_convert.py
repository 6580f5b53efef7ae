"""sensor_msgs/Image payload -> numpy, without cv_bridge and without ROS (so it is unit-testable).

Colour: bgr8, rgb8, bgra8, rgba8, mono8 (and mono16, scaled) -> BGR uint8 (H, W, 3).
Depth: 32FC1 metres, 16UC1 millimetres (0 = invalid -> NaN) -> float32 metres (H, W).
Everything else raises ImageFormatError with a message naming the encoding.
"""
import numpy as np

import cv2

COLOUR = {'bgr8': (np.uint8, 3), 'rgb8': (np.uint8, 3), 'bgra8': (np.uint8, 4), 'rgba8': (np.uint8, 4),
          'mono8': (np.uint8, 1), '8uc1': (np.uint8, 1), '8uc3': (np.uint8, 3), 'mono16': (np.uint16, 1)}
DEPTH = {'32fc1': np.float32, '16uc1': np.uint16, 'mono16': np.uint16}


class ImageFormatError(ValueError):
    pass


def _view(data, height, width, step, dtype, channels, is_bigendian):
    if height <= 0 or width <= 0:
        raise ImageFormatError('empty image (%dx%d)' % (width, height))
    dt = np.dtype(dtype).newbyteorder('>' if is_bigendian else '<')
    row = width * channels * dt.itemsize
    if step < row:
        raise ImageFormatError('step %d < width*channels*bytes %d' % (step, row))
    buf = np.frombuffer(bytes(data) if not isinstance(data, (bytes, bytearray, memoryview)) else data,
                        np.uint8)
    if buf.size < step * height:
        raise ImageFormatError('image data has %d bytes, expected %d (step %d x height %d)'
                               % (buf.size, step * height, step, height))
    rows = buf[:step * height].reshape(height, step)[:, :row]
    arr = np.ascontiguousarray(rows).view(dt).reshape(height, width, channels)
    return arr.astype(dt.newbyteorder('='), copy=False)


def to_bgr(data, height, width, step, encoding, is_bigendian=False):
    enc = (encoding or '').lower()
    if enc not in COLOUR:
        raise ImageFormatError("unsupported colour encoding '%s' (use bgr8, rgb8, bgra8, rgba8 or mono8)"
                               % encoding)
    dtype, ch = COLOUR[enc]
    a = _view(data, height, width, step, dtype, ch, is_bigendian)
    if enc == 'mono16':
        a = (a >> 8).astype(np.uint8)
    if ch == 1:
        return cv2.cvtColor(a[..., 0], cv2.COLOR_GRAY2BGR)
    if enc in ('rgb8',):
        return np.ascontiguousarray(a[..., ::-1])
    if enc == 'bgra8':
        return np.ascontiguousarray(a[..., :3])
    if enc == 'rgba8':
        return np.ascontiguousarray(a[..., 2::-1])
    return a if a.flags['C_CONTIGUOUS'] else np.ascontiguousarray(a)


def to_depth_m(data, height, width, step, encoding, is_bigendian=False):
    enc = (encoding or '').lower()
    if enc not in DEPTH:
        raise ImageFormatError("unsupported depth encoding '%s' (use 32FC1 metres or 16UC1 millimetres)"
                               % encoding)
    a = _view(data, height, width, step, DEPTH[enc], 1, is_bigendian)[..., 0]
    if DEPTH[enc] == np.uint16:
        d = a.astype(np.float32) * 0.001
        d[a == 0] = np.nan
        return d
    d = a.astype(np.float32, copy=True)
    d[d <= 0] = np.nan
    return d
