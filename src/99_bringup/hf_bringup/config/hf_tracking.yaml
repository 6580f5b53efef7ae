# tracking_node (hf_tracking): SORT tracks per camera, 360-degree registration, feature bank, re-id.
# Every key is validated (a misspelled key is fatal); see docs/hf_tracking.md. The in-process evaluation
# reads the `core` section (TargetTracker config) from this file too.
bank_file: ~/.ros/hf_tracking/bank.npz   # loaded at start when it exists; saved after each registration
base_frame: base_link
tf_timeout: 0.1
sync_wait: 0.1                 # s (wall) an active-camera frame waits for the other camera's frame of the same stamp
camera_timeout: 1.0            # s without frames from a camera: diagnostics report it silent
subscribe_cameras: [fisheye, rgbd]   # perception/<camera>/persons subscribed
core:
  use_reid: true                 # ablation w/o re-id (paper baseline: nearest track after a loss)
  use_motion: true               # ablation w/o motion model (re-id on every frame with embeddings)
  use_face: true                 # ablation w/o face
  use_torso: true                # ablation w/o torso
  thresholds:                    # cosine threshold to the bank mean, per embedding model name
    sim_face_v1: 0.8             # hf_sim synthetic embeddings (designed around the paper's 0.8)
    sim_torso_v1: 0.8
    dlib_resnet_v1: 0.90         # = hf_perception pairwise threshold; calibrate_face.py: bank-mean genuine >= 0.94, impostor <= 0.88
    hf_torso_v1: 0.70            # tests/benchmarks/calibrate_torso.py (PETS09): false accept 0.6 %, reject 48 %
    hf_torso_market_v1: 0.68     # calibrate_torso.py (PETS09, bank mean): false accept 0.6 %, reject 40 % (at 0.675)
    hf_torso_market_v2: 0.55     # torso_model hf_torso_market_v2; calibrate_torso.py (PETS09, bank mean): false accept 0.6 %, reject 34 % (at 0.55)
  bank_topk:                     # beyond the paper: score = mean cosine to the k nearest bank embeddings, not to the bank mean
    sim_face_v1: 10              # (a back view is compared with the registration's backs; 30+15 trials: lost 8->3/30, wrong 4->0/30)
    sim_torso_v1: 10             # models not listed (dlib_resnet_v1, hf_torso_v1: thresholds calibrated on the mean) keep the mean
  reid_margin: 0.05              # best must beat the second best candidate by this
  reid_confirmations: 3          # consecutive embedding frames the same candidate must win
  reid_min_mean_excess: 0.02     # ... with this mean excess over the threshold
  verify_min_excess: 0.02        # a provisional association (bearing hand-over, re-attach) must clear the threshold by as much (75+15 trials: a look-alike at +0.00 was kept for 2.4 s; 0.0 -> 0.02: lost 3->2/75, wrong 1->0/75 and 1->0/15)
  face_veto: 0.3                 # a visible face this far below its threshold rejects the candidate
  reid_grace: 2.0                # s REIDENTIFYING before SEARCHING
  swap_check_period: 1.0         # s between appearance checks of the tracked target
  swap_fail_checks: 2
  swap_margin: 0.05
  swap_reject_time: 3.0
  continuity_thresholds:         # a failing check passes when the track still looks as at its last confirmation (pairwise cosine), and more so than anyone else
    hf_torso_market_v1: 0.6      # chosen leave-one-sequence-out on the real videos (docs/hf_tracking.md); the simulator's models are not listed
  overlap_iou: 0.1
  reattach_check_frames: 3
  jump_iou: 0.3                  # target box vs its motion prediction below this: appearance check
  naive_grace: 0.5               # w/o re-id: s before the nearest track is adopted
  motion_reacquire: false        # beyond the paper: a fragmented track near the predicted position inherits the target (crowd, 45 trials: no gain)
  reacquire_window: 1.0
  reacquire_gate: 0.5
  reacquire_gate_rate: 1.0
  reacquire_exclusion: 2.0
  reach_speed: 0.0               # m/s: re-id candidates out of a walker's reach of the last position are not the target (0 = off; crowd: no gain)
  reach_margin: 1.0
  lookalike_face_required: true  # someone else in the target's clothes seen: re-id by clothes alone waits for the face (crowd wrong person 15 -> 8 of 45)
  lookalike_memory: 60.0
  track_max_age: 1.0             # s a SORT track survives without detections
  # SortTracker overrides (iou_threshold, min_hits, ...); see docs. ByteTrack: detections below high_score
  # (= hf_perception's person_score_threshold) only extend tracks; min_score = its low_score_threshold;
  # low_max_gap: they also re-attach confirmed tracks missed for up to 1 s (real video, leave-one-sequence-out)
  # 0 on the robot: at 1.0 s the rendered demo (ROS, fisheye at walking pace) re-attached the target's track to
  # another person's low-score box within 7 s of walking and lost the target for good (docs/hf_tracking.md)
  sort: {min_score: 0.03, high_score: 0.11, low_max_gap: 0.0}
  cameras:
    fisheye: {model: equidistant, focal_px: 262.0, rate_hz: 15.0}   # robot.yaml
    rgbd: {model: pinhole, focal_px: 457.0, rate_hz: 15.0}          # 640 px, 70 deg HFOV
  handover_window: 1.5
  handover_gate_deg: 12.0
  link_max_age: 0.3
  registration_duration: 20.0
  face_bank_size: 100
  torso_bank_size: 100
  registration_camera: fisheye
  registration_min_per_bin: 3
  registration_min_samples: 10
  registration_require_all_bins: false
  registration_ambiguity: 0.8
  registration_lost_timeout: 3.0
  registration_noreid_time: 1.0
  seed: 0
  sample_max_occlusion: 0.25     # learn an embedding (bank, online re-id) only when nearer people cover at most this of its torso box
  reid_mode: online              # beyond the paper: the target learnt against the other tracks beside it (paper = cosine to the bank); docs/hf_tracking.md
  online_l2: 0.01
  online_min_negatives: 5
  online_max_negatives: 300
  online_refit_period: 0.5
  online_cosine_floor: 0.0       # the classifier ranks and vetoes only candidates that pass the paper's threshold
  online_check_classifier: true  # the check of the target's own track: the classifier alone (still the target, not one of the others?)
  online_update_positives: true
