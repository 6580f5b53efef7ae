# State of the registered target as seen by tracking/re-id (published on tracking/target).
# header.frame_id = base_link (frame of `position`); header.stamp = stamp of the latest processed frame.
uint8 IDLE=0            # no bank loaded / nothing to follow
uint8 REGISTERING=1     # 360-degree registration running
uint8 TRACKING=2        # the target track is known and seen in the active camera
uint8 REIDENTIFYING=3   # target track lost or not yet known: re-id is running on candidates
uint8 SEARCHING=4       # target not found for longer than the re-id grace period

int8 SIDE_UNKNOWN=0
int8 SIDE_LEFT=1        # +y in base_link (REP-103)
int8 SIDE_RIGHT=-1

Header header
uint8 state
string camera                 # active camera: "fisheye" or "rgbd"
int32 target_track_id         # -1 when unknown
float32 face_similarity       # last cosine similarity of the target's face to the bank mean; NaN if none
float32 torso_similarity      # same for the torso; NaN if none
BoundingBox2D bbox            # target body box in the active camera image (width 0 when not seen)
uint32 image_width
uint32 image_height
bool position_valid
geometry_msgs/Point position  # target position in base_link (metres); NaN when unknown
int8 last_seen_side           # SIDE_* where the target was last seen
float32 seconds_since_seen    # 0 while seen
bool provisional              # TRACKING on an association still awaiting its appearance check (hand-over by
                              # bearing, re-attach after a gap, a jump): act on it, do not remember it yet
string message                # human-readable reason for the state (e.g. "no bank loaded")
