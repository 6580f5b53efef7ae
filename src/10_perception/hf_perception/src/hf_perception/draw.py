"""Debug drawing of a PersonFrame onto a BGR image."""
import cv2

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
