# Decision of the following layer (following/state), one per control cycle.
uint8 IDLE=0          # no target / not registered: base stopped
uint8 SERVO=1         # fisheye: target box handed to the visual servo -> following/cmd_request
uint8 GOAL=2          # RGBD: target position -> following/local_goal
uint8 HOLD_GOAL=3     # RGBD target just lost: keeping the last goal (2 s)
uint8 SEARCH=4        # rotating toward the side where the target was last seen
uint8 GAVE_UP=5       # searched longer than the give-up time: stopped

Header header
uint8 mode
string active_camera          # "fisheye" or "rgbd"
string action_mode            # ablation: "both", "servo_only", "planner_only"
float32 target_distance       # metres in base_link, NaN when unknown
string reason
