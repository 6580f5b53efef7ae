"""Debug drawing of a PersonFrame onto a BGR image (perception/<cam>/debug_image: the annotated camera image)."""
import cv2

from hf_common.geometry import iou_matrix
from hf_common.types import box_valid

_LIMBS = ((5, 7), (7, 9), (6, 8), (8, 10), (5, 6), (5, 11), (6, 12), (11, 12), (11, 13), (13, 15), (12, 14),
          (14, 16), (0, 1), (0, 2), (1, 3), (2, 4))


def _rect(img, b, colour, t=2):
    if box_valid(b):
        cv2.rectangle(img, (int(b[0]), int(b[1])), (int(b[0] + b[2]), int(b[1] + b[3])), colour, t)


def draw_frame(img, frame, kp_threshold=0.5):
    for p in frame.persons:
        _rect(img, p.bbox, (0, 255, 0))
        _rect(img, p.torso_bbox, (255, 128, 0), 1)
        _rect(img, p.face_bbox, (0, 0, 255), 1)
        k = p.keypoints
        for a, b in _LIMBS:
            if k[a, 2] >= kp_threshold and k[b, 2] >= kp_threshold:
                cv2.line(img, (int(k[a, 0]), int(k[a, 1])), (int(k[b, 0]), int(k[b, 1])), (0, 255, 255), 1)
        label = '%.2f' % p.score
        if p.position[2] == p.position[2]:
            label += ' z%.1fm' % p.position[2]
        cv2.putText(img, label, (int(p.bbox[0]), max(10, int(p.bbox[1]) - 4)), cv2.FONT_HERSHEY_SIMPLEX, 0.45,
                    (0, 255, 0), 1)
    return img


def track_ids(frame, tracks, min_iou=0.3):
    """Per person of `frame`, the track ID of the best-overlapping (IoU >= min_iou) box in `tracks`
    [(box, track_id), ...] (the tracker's output for this or the previous frame), or None."""
    if not tracks or not frame.persons:
        return [None] * len(frame.persons)
    m = iou_matrix([p.bbox for p in frame.persons], [b for b, _ in tracks])
    best = m.argmax(1)
    return [tracks[j][1] if m[i, j] >= min_iou else None for i, j in enumerate(best)]


def annotate(img, frame, tracks=None, target=None, scale=1.0, kp_threshold=0.5):
    """The annotated camera image of perception/<cam>/debug_image: boxes, keypoints and detector scores
    (draw_frame), each person's track ID ('#7') from `tracks` [(box, track_id), ...] and the target
    (`target`: (track_id, label), e.g. 'TARGET f0.82 t0.71') in a thick red box; then scaled by `scale`."""
    draw_frame(img, frame, kp_threshold)
    target_id, target_label = target if target is not None else (None, '')
    for p, tid in zip(frame.persons, track_ids(frame, tracks)):
        if tid is None or not box_valid(p.bbox):
            continue
        x, y = int(p.bbox[0]), int(p.bbox[1] + p.bbox[3])
        text = '#%d' % tid
        if tid == target_id:
            _rect(img, p.bbox, (0, 0, 255), 4)
            text += ' ' + target_label if target_label else ''
        cv2.putText(img, text, (x + 2, min(img.shape[0] - 4, y - 6)), cv2.FONT_HERSHEY_SIMPLEX, 0.6,
                    (0, 0, 255) if tid == target_id else (255, 255, 255), 2)
    if scale != 1.0:
        img = cv2.resize(img, (max(1, int(round(img.shape[1] * scale))), max(1, int(round(img.shape[0] * scale)))),
                         interpolation=cv2.INTER_AREA)
    return img
