"""The paper's variants (Table tbl:baselines) as switches of the tracker and the following controller: one home
for the simulator evaluation (hf_evaluation) and follow_video, which run the same variants."""

VARIANT_SWITCHES = {
    'ours': dict(use_reid=True, use_motion=True, use_torso=True, use_face=True, action_mode='both'),
    'wo_reid': dict(use_reid=False, use_motion=True, use_torso=False, use_face=False, action_mode='both'),
    'wo_motion': dict(use_reid=True, use_motion=False, use_torso=True, use_face=True, action_mode='both'),
    'wo_torso': dict(use_reid=True, use_motion=True, use_torso=False, use_face=True, action_mode='both'),
    'wo_face': dict(use_reid=True, use_motion=True, use_torso=True, use_face=False, action_mode='both'),
    'wo_visualservo': dict(use_reid=True, use_motion=True, use_torso=True, use_face=True,
                           action_mode='planner_only'),
    'wo_pathplanning': dict(use_reid=True, use_motion=True, use_torso=True, use_face=True,
                            action_mode='servo_only'),
}
