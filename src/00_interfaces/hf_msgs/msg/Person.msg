# One person seen in one camera image (detector output, optionally tracked).
# COCO keypoint order: 0 nose, 1 l_eye, 2 r_eye, 3 l_ear, 4 r_ear, 5 l_shoulder, 6 r_shoulder,
# 7 l_elbow, 8 r_elbow, 9 l_wrist, 10 r_wrist, 11 l_hip, 12 r_hip, 13 l_knee, 14 r_knee,
# 15 l_ankle, 16 r_ankle.
int32 NO_TRACK=-1

int32 track_id                 # tracker ID; NO_TRACK (-1) when not (yet) tracked
BoundingBox2D bbox             # body box, pixels
float32 score                  # detector confidence 0..1
Keypoint[17] keypoints         # COCO order (see above)

bool has_face                  # a detected face box was matched to the pose face box (IoU > 0.75)
BoundingBox2D face_bbox        # detected face box (valid when has_face)
float32[] face_embedding       # L2-normalised; empty when not computed this frame
string face_model              # embedding model id, e.g. "dlib_resnet_v1"

BoundingBox2D torso_bbox       # pose-induced torso box (shoulders + hips); width 0 when not visible
float32[] torso_embedding      # L2-normalised; empty when not computed this frame
string torso_model             # embedding model id

geometry_msgs/Point position   # torso centre in the camera optical frame (metres); NaN when unknown
float32 viewpoint_deg          # estimated body yaw w.r.t. the camera (0 = facing it, 180 = back); NaN unknown
