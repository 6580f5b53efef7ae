"""Build the photo-textured person cut-outs used in rendered mode (run once; the PNGs are committed).

    python3 -m hf_sim.make_textures      # writes src/hf_sim/textures/person<k>_{front,back,side}.png

Source: `ultralytics/assets/bus.jpg`, shipped by the ultralytics pip package (AGPL-3.0; installed here
for hf_perception's model export). The two full-body pedestrians are located with YOLO11n-pose
(hf_perception's ONNX model) and cut out with OpenCV GrabCut seeded by their skeletons. Views:
  front - the cut-out itself (person 0: beige coat, person 1: black coat over a red shirt),
  back  - mirrored, the head replaced by painted hair, the clothing smoothed (no face, no buttons),
  side  - the front narrowed to 55 % (a body seen from the side is narrower).
RGBA, alpha = silhouette; 0.4 px per mm of the source is kept (no upscaling).
"""
import os

import cv2
import numpy as np

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'textures')
SKELETON = [(5, 7), (7, 9), (6, 8), (8, 10), (5, 6), (5, 11), (6, 12), (11, 12), (11, 13), (13, 15), (12, 14),
            (14, 16), (0, 5), (0, 6)]
HAIR = [(25, 30, 40), (30, 28, 30)]      # BGR, dark brown / black


def _source():
    import ultralytics
    path = os.path.join(os.path.dirname(ultralytics.__file__), 'assets', 'bus.jpg')
    img = cv2.imread(path)
    if img is None:
        raise FileNotFoundError(path)
    return img, path


def _cutout(img, det):
    x, y, w, h = [int(round(v)) for v in det.bbox]
    k = det.keypoints
    mask = np.full(img.shape[:2], cv2.GC_BGD, np.uint8)
    mask[max(0, y - 6):y + h + 6, max(0, x - 6):x + w + 6] = cv2.GC_PR_BGD
    inner = np.zeros(img.shape[:2], np.uint8)
    for a, c in SKELETON:
        if k[a, 2] > 0.5 and k[c, 2] > 0.5:
            cv2.line(inner, tuple(int(v) for v in k[a, :2]), tuple(int(v) for v in k[c, :2]), 1, 9)
    torso = [k[j, :2] for j in (5, 6, 12, 11) if k[j, 2] > 0.5]
    if len(torso) == 4:
        cv2.fillPoly(inner, [np.array(torso, np.int32)], 1)
    cv2.circle(inner, tuple(int(v) for v in k[0, :2]), int(0.03 * h), 1, -1)
    envelope = cv2.dilate(inner, np.ones((int(0.16 * w) | 1, int(0.16 * w) | 1), np.uint8))
    mask[(cv2.dilate(inner, np.ones((25, 25), np.uint8)) > 0) & (mask == cv2.GC_PR_BGD)] = cv2.GC_PR_FGD
    mask[inner > 0] = cv2.GC_FGD
    bg, fg = np.zeros((1, 65)), np.zeros((1, 65))
    cv2.setRNGSeed(0)
    cv2.grabCut(img, mask, None, bg, fg, 8, cv2.GC_INIT_WITH_MASK)
    m = np.where((mask == 1) | (mask == 3), 255, 0).astype(np.uint8)
    m[envelope == 0] = 0
    m = cv2.morphologyEx(m, cv2.MORPH_OPEN, np.ones((5, 5), np.uint8))
    n, lab, st, _ = cv2.connectedComponentsWithStats(m)
    m = np.where(lab == 1 + np.argmax(st[1:, cv2.CC_STAT_AREA]), 255, 0).astype(np.uint8)
    ys, xs = np.nonzero(m)
    y0, y1, x0, x1 = ys.min(), ys.max() + 1, xs.min(), xs.max() + 1
    # square-ish margin so the narrowed side view still fits
    rgb = img[y0:y1, x0:x1].copy()
    a = m[y0:y1, x0:x1]
    rgb[a == 0] = 0
    head = (k[0, :2] - (x0, y0), np.linalg.norm(k[3, :2] - k[4, :2]) if k[3, 2] > 0.3 and k[4, 2] > 0.3
            else 0.09 * (y1 - y0))
    return rgb, a, head


def _back(rgb, a, head, hair):
    out = cv2.medianBlur(cv2.flip(rgb, 1), 9)
    a2 = cv2.flip(a, 1).copy()
    (hx, hy), ear = head
    hx = rgb.shape[1] - 1 - hx
    hh = rgb.shape[0]
    rx, ry = 0.040 * hh, 0.058 * hh
    # head silhouette region: everything above the neck inside the alpha
    neck_y = int(hy + 0.9 * ry)
    hmask = np.zeros_like(a2)
    cv2.ellipse(hmask, (int(hx), int(hy - 0.2 * ry)), (int(rx), int(ry)), 0, 0, 360, 255, -1)
    r = ry
    rng = np.random.default_rng(1)
    tex = np.clip(np.array(hair, float)[None, None] + rng.normal(0, 10, out.shape[:2] + (1,)), 0, 255).astype(np.uint8)
    tex = cv2.blur(tex, (1, 7))
    region = (hmask > 0) | ((a2 > 0) & (np.arange(hh)[:, None] < neck_y - 0.6 * r))
    out[region] = tex[region]
    a2[hmask > 0] = 255
    out[a2 == 0] = 0
    return out, a2


def _side(rgb, a):
    w2 = max(8, int(rgb.shape[1] * 0.55))
    pad = (rgb.shape[1] - w2) // 2
    img = np.zeros_like(rgb)
    al = np.zeros_like(a)
    img[:, pad:pad + w2] = cv2.resize(rgb, (w2, rgb.shape[0]), interpolation=cv2.INTER_AREA)
    al[:, pad:pad + w2] = cv2.resize(a, (w2, rgb.shape[0]), interpolation=cv2.INTER_NEAREST)
    return img, al


def _bleed(img, alpha, iters=12):
    """Fill transparent pixels with the nearest opaque colour so the silhouette mesh's border cells
    (which may sample a few transparent texels) do not show a dark fringe."""
    img = img.copy()
    known = alpha > 127
    k = np.ones((3, 3), np.uint8)
    for _ in range(iters):
        grown = cv2.dilate(known.astype(np.uint8), k) > 0
        ring = grown & ~known
        if not ring.any():
            break
        blur = cv2.blur(img.astype(np.float32) * known[..., None], (3, 3))
        wsum = cv2.blur(known.astype(np.float32), (3, 3))
        fill = blur / np.maximum(wsum[..., None], 1e-6)
        img[ring] = np.clip(fill[ring], 0, 255).astype(np.uint8)
        known = grown
    return img


def build(out_dir=OUT):
    from hf_perception.detector import PoseDetector
    img, _ = _source()
    dets = PoseDetector(input_size=640).detect(img)
    # the two complete pedestrians: tall boxes fully inside the image, left to right
    full = [d for d in dets if d.bbox[0] > 5 and d.bbox[0] + d.bbox[2] < img.shape[1] - 5 and d.bbox[3] > 400]
    full.sort(key=lambda d: d.bbox[0])
    if len(full) < 2:
        raise RuntimeError('expected two full pedestrians in bus.jpg, found %d' % len(full))
    os.makedirs(out_dir, exist_ok=True)
    files = []
    for k, det in enumerate(full[:2]):
        rgb, a, head = _cutout(img, det)
        views = {'front': (rgb, a), 'back': _back(rgb, a, head, HAIR[k]), 'side': _side(rgb, a)}
        for name, (im, al) in views.items():
            im = _bleed(im, al)
            path = os.path.join(out_dir, 'person%d_%s.png' % (k, name))
            cv2.imwrite(path, np.dstack([im, al]))
            files.append(path)
    return files


if __name__ == '__main__':
    for f in build():
        print(f)
