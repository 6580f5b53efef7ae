"""Synthetic identities: face and torso embedding generators with viewpoint/distance-dependent quality.

Each identity has a face vector (128-d) and torso appearance made of a shared clothing vector plus
front- and back-specific parts (256-d). An observed embedding is the view blend plus isotropic noise
whose size grows with distance and (for faces) with the yaw away from the camera, times a random
per-observation quality factor (lighting, motion blur). The interferer's clothing vector is built
with a chosen cosine `torso_similarity` to the target's, its face is independent.
See docs/hf_sim.md for the resulting similarity distributions against a 360-degree bank mean.
"""
import math
from dataclasses import dataclass

import numpy as np

FACE_MODEL = 'sim_face_v1'
TORSO_MODEL = 'sim_torso_v1'
FACE_DIM = 128
TORSO_DIM = 256


def _unit(v):
    return v / np.linalg.norm(v)


@dataclass
class Identity:
    index: int
    face: np.ndarray
    torso_front: np.ndarray
    torso_back: np.ndarray

    def torso_view(self, viewpoint_rad):
        wf = 0.5 * (1 + math.cos(viewpoint_rad))
        return _unit(wf * self.torso_front + (1 - wf) * self.torso_back)


@dataclass
class EmbeddingModel:
    # noise norms (relative to the unit signal): sigma = base + per_m * distance (times quality factor)
    face_base: float = 0.22
    face_per_m: float = 0.08
    face_per_rad: float = 0.30        # grows with |viewpoint| (profile views are worse)
    face_max_dist: float = 4.5        # m: no face embedding beyond this
    face_max_yaw_deg: float = 60.0    # no face when turned further away
    face_min_px: float = 18.0         # face box height (px) below which the face is not detected
    torso_base: float = 0.25
    torso_per_m: float = 0.04
    torso_min_px: float = 24.0
    quality_sigma: float = 0.30       # log-normal spread of the per-observation noise factor
    front_back_cos: float = 0.70      # cosine between an identity's own front and back torso appearance
    torso_similarity: float = 0.80    # cosine between interferer's and target's clothing vectors

    def noisy(self, rng, base, sigma):
        n = rng.normal(size=base.shape) * (sigma / math.sqrt(base.size))
        return _unit(base + n).astype(np.float32)

    def face_embedding(self, rng, ident: Identity, distance, viewpoint_rad):
        q = math.exp(rng.normal() * self.quality_sigma)
        sigma = (self.face_base + self.face_per_m * distance + self.face_per_rad * abs(viewpoint_rad)) * q
        return self.noisy(rng, ident.face, sigma)

    def torso_embedding(self, rng, ident: Identity, distance, viewpoint_rad):
        q = math.exp(rng.normal() * self.quality_sigma)
        sigma = (self.torso_base + self.torso_per_m * distance) * q
        return self.noisy(rng, ident.torso_view(viewpoint_rad), sigma)


def make_identities(n, seed, model: EmbeddingModel, similar_pairs=()):
    """`n` identities from `seed`; for each (a, b) in similar_pairs identity b's clothing resembles a's
    with cosine model.torso_similarity (applied in order)."""
    rng = np.random.default_rng(np.random.SeedSequence([seed, 7919]))
    # shared clothing part c, view-specific parts; front = unit(c + beta u_f), back = unit(c + beta u_b)
    beta = math.sqrt(1.0 / model.front_back_cos - 1.0)
    clothing = [_unit(rng.normal(size=TORSO_DIM)) for _ in range(n)]
    for a, b in similar_pairs:
        r = rng.normal(size=TORSO_DIM)
        r -= r.dot(clothing[a]) * clothing[a]
        clothing[b] = _unit(model.torso_similarity * clothing[a]
                            + math.sqrt(max(0.0, 1 - model.torso_similarity ** 2)) * _unit(r))
    out = []
    for i in range(n):
        uf = _unit(rng.normal(size=TORSO_DIM))
        ub = _unit(rng.normal(size=TORSO_DIM))
        out.append(Identity(i, _unit(rng.normal(size=FACE_DIM)).astype(np.float32),
                            _unit(clothing[i] + beta * uf), _unit(clothing[i] + beta * ub)))
    # similar people also share the view-specific parts partially (same kind of jacket front/back)
    for a, b in similar_pairs:
        ia, ib = out[a], out[b]
        s = model.torso_similarity
        ib.torso_front = _unit(s * ia.torso_front + math.sqrt(1 - s * s) * _unit(ib.torso_front - ib.torso_front.dot(ia.torso_front) * ia.torso_front))
        ib.torso_back = _unit(s * ia.torso_back + math.sqrt(1 - s * s) * _unit(ib.torso_back - ib.torso_back.dot(ia.torso_back) * ia.torso_back))
    return out
