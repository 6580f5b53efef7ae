"""When perception computes embeddings (ROS-free): perception_node and follow_video share this rule.

Embeddings are computed while tracking asks for them (`need`, tracking/need_embeddings) on the active camera,
at most `max_rate` Hz (0 = every frame), and besides at `rate` Hz when that is > 0. Times are frame stamps, so
a recorded video replays the node's timing exactly.
"""


class EmbeddingGate:
    def __init__(self, rate=0.0, max_rate=8.0, only_when_active=True):
        self.rate, self.max_rate, self.only_when_active = float(rate), float(max_rate), bool(only_when_active)
        self.last = -1e9

    def want(self, stamp, need, active, camera):
        """Whether the frame at `stamp` of `camera` gets embeddings (`active`: the active camera's name, None
        or '' while unknown)."""
        if stamp < self.last:
            self.last = -1e9   # time went backwards (sim restart)
        since = stamp - self.last
        active_ok = (not self.only_when_active) or active in (None, '', camera)
        if need and active_ok and (self.max_rate <= 0 or since >= 1.0 / self.max_rate - 1e-3):
            return True
        return self.rate > 0 and since >= 1.0 / self.rate - 1e-3

    def done(self, stamp):
        """The frame at `stamp` got embeddings."""
        self.last = stamp
