"""Pairs an rgb frame with the depth image of the same instant (ROS-free; the rgbd node uses it).

Rgb and depth arrive on two topics, each on its own subscriber thread. Pairing an rgb frame with "the newest
depth image" takes the wrong one whenever the rgb callback runs before its depth message has arrived (the
previous depth) or after the next one has (a slow frame): one frame apart while the robot turns at 2 rad/s is
~8 degrees, so the torso patch samples the wall behind the person. In one demo bag 46 of 786 rgbd positions
(6 %) lay beyond both people, 44 of them while the robot turned faster than 0.5 rad/s. DepthBuffer keeps the last few depth images and returns the one
whose stamp is nearest the rgb stamp, waiting a little for a depth image that has not arrived yet.
"""
import collections
import threading
from typing import Any, Optional, Tuple


class DepthBuffer:
    def __init__(self, size: int = 10):
        if size < 1:
            raise ValueError('DepthBuffer size must be >= 1, got %r' % size)
        self._frames = collections.deque(maxlen=size)   # (stamp, depth), in arrival order
        self._cv = threading.Condition()

    def add(self, stamp: float, depth: Any) -> None:
        with self._cv:
            if self._frames and stamp < self._frames[-1][0] - 1.0:
                self._frames.clear()    # time jumped back (bag loop, sim restart): old frames never match
            self._frames.append((float(stamp), depth))
            self._cv.notify_all()

    def clear(self) -> None:
        with self._cv:
            self._frames.clear()

    def newest_stamp(self) -> Optional[float]:
        with self._cv:
            return max(s for s, _ in self._frames) if self._frames else None

    def match(self, stamp: float, max_dt: float, wait: float = 0.0,
              exact_dt: float = 1e-4) -> Tuple[Optional[Any], Optional[float]]:
        """(depth, |stamp difference|) of the buffered depth image nearest `stamp`, or (None, dt or None).

        Waits up to `wait` seconds while no depth image at or after `stamp` (within `exact_dt`) is buffered,
        because the depth of this very frame may still be on its way; then takes the nearest one, and None
        when it is more than `max_dt` away (dt is then that smallest difference, None for an empty buffer).
        """
        def arrived():
            return any(s >= stamp - exact_dt for s, _ in self._frames)

        with self._cv:
            if wait > 0 and not arrived():
                self._cv.wait_for(arrived, timeout=wait)
            if not self._frames:
                return None, None
            s, depth = min(self._frames, key=lambda f: abs(f[0] - stamp))
            dt = abs(s - stamp)
            return (depth, dt) if dt <= max_dt else (None, dt)
