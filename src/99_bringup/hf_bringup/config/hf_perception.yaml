# hf_perception: one node per camera (perception_node, ~camera = fisheye | rgbd). Loaded by
# launch/include/hf_perception.launch into the launch namespace, so each top-level key is a node name and its
# keys are that node's private parameters. Every key is validated (misspelled = fatal); see docs/hf_perception.md.
perception_fisheye:
  camera: fisheye
  frame_id: ''                    # '' = image header frame_id
  base_frame: base_link           # floor frame for the ground-plane position (tf base_link -> camera)
  embedding_rate: 0.0             # Hz of embeddings when not needed (0 = only on tracking/need_embeddings)
  max_embedding_rate: 8.0         # Hz cap while needed (the paper's re-id rate)
  embeddings_only_when_active: true
  debug_image_rate: 2.0
  model_dir: ''                   # '' = $HF_MODEL_DIR
  threads: 2
  pose_input_size: 448            # letterbox long side (multiple of 32): speed vs small-person recall
  pose_border: 32                 # grey border around the letterboxed image (YOLO11n-pose misses people at the input edges)
  person_score_threshold: 0.11    # chosen with input size and border on 3 sequences (docs/hf_perception.md)
  low_score_threshold: 0.03       # ByteTrack: 0.03-0.11 published to extend tracks only (= hf_tracking sort min_score/high_score)
  far_roi: [0.09, 0.33, 0.91, 0.67]   # second pass on the horizon band (+-55 deg azimuth, +-40 deg elevation): people at 5-8 m (docs/hf_sim.md)
  far_roi_input_size: 512         # ~1.8x the full pass's scale on the band, ~0.6x its cost
  keypoint_refine: true           # embedding frames: keypoints of small people from a pose pass on their crop (viewpoint bins)
  keypoint_refine_max_people: 1   # the tallest (nearest) person only: each is one more pose pass
  keypoint_refine_input_size: 320
  keypoint_threshold: 0.5
  face_detector: crop
  face_match_iou: 0.3             # paper: 0.75; RetinaFace boxes vs the ear-to-ear square overlap 0.4-0.8
  min_face_size: 20.0
  use_face: true
  use_torso: true
  border_px: 2.0                  # no ground position when the box bottom is this close to the image bottom
  ground_max_range: 15.0
  torso_height: 1.0               # reported position = floor point raised by this (torso centre)
perception_rgbd:
  camera: rgbd
  frame_id: ''
  embedding_rate: 0.0
  max_embedding_rate: 8.0
  embeddings_only_when_active: true
  depth_max_dt: 0.1               # s between rgb and depth stamps
  depth_wait: 0.05                # s an rgb frame waits for the depth image of its stamp
  depth_buffer: 10                # depth images kept for pairing by stamp
  debug_image_rate: 2.0
  model_dir: ''
  threads: 2
  pose_input_size: 448
  pose_border: 32                 # grey border around the letterboxed image (YOLO11n-pose misses people at the input edges)
  person_score_threshold: 0.11    # chosen with input size and border on 3 sequences (docs/hf_perception.md)
  low_score_threshold: 0.03       # ByteTrack: 0.03-0.11 published to extend tracks only (= hf_tracking sort min_score/high_score)
  keypoint_refine: true           # embedding frames: keypoints of small people from a pose pass on their crop (viewpoint bins)
  keypoint_refine_max_people: 1   # the tallest (nearest) person only: each is one more pose pass
  keypoint_refine_input_size: 320
  keypoint_threshold: 0.5
  face_detector: crop
  face_match_iou: 0.3
  min_face_size: 20.0
  use_face: true
  use_torso: true
  depth_inner_fraction: 0.5       # central part of the torso box whose median depth is used
  min_depth: 0.2
  max_depth: 10.0
