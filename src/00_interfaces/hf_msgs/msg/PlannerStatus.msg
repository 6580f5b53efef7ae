# Local planner diagnostics, one per control cycle (local_planner/status).
uint8 MODE_IDLE=0           # no fresh request: braking to stop
uint8 MODE_VELOCITY=1       # tracking a requested velocity (following/cmd_request)
uint8 MODE_GOAL=2           # driving to a local goal (following/local_goal)
uint8 MODE_PASSTHROUGH=3    # ablation "w/o path planning": request clamped to limits only

Header header
uint8 mode
bool emergency_stop          # the independent e-stop fired this cycle
bool intervened              # the output differs from the request for safety this cycle
uint32 interventions         # count since start
uint32 sampled_trajectories
uint32 admissible_trajectories
float32 min_clearance        # metres from the footprint to the nearest obstacle now
float32 cycle_ms
string reason                # why it intervened / stopped, empty when nominal
