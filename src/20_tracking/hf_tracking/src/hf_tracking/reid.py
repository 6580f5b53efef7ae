"""Re-identification against the feature bank (ROS-free), as in the paper plus safeguards.

Paper: mean of the bank embeddings per part; cosine similarity of a candidate's face and torso embedding to
those means (per model `bank_topk` replaces the mean by the k nearest bank embeddings, see FeatureBank.similarity); score = max(face, torso); the best candidate above the threshold is the target. Thresholds here
are per embedding model (`thresholds: {model: cosine}`), so the score of a candidate is the largest *excess*
over the threshold of its part (with equal thresholds this ranks exactly like max(face, torso)).
Safeguards: the best candidate must beat the second best by `margin`, and (in the tracker) win on
`confirmations` consecutive frames with embeddings before it becomes the target.
"""
import math
from dataclasses import dataclass
from typing import List, Optional, Sequence

import numpy as np

NAN = float('nan')


@dataclass
class Score:
    face: float = NAN      # cosine similarity to the bank's face mean, NaN when not available
    torso: float = NAN
    excess: float = NAN    # max over parts of (similarity - threshold of that part's model), NaN when none

    @property
    def valid(self):
        return math.isfinite(self.excess)


@dataclass
class Decision:
    index: int             # index into the candidate list of the accepted candidate, -1 when none
    scores: List[Score]
    reason: str


def score_candidate(bank, face_vec: Optional[np.ndarray], torso_vec: Optional[np.ndarray], thresholds,
                    use_face=True, use_torso=True, face_veto=math.inf, topk=None) -> Score:
    """Score one candidate. Vectors must already be validated (L2-normalised, the bank's model and dim).
    Beyond the paper: a visible face that is more than `face_veto` below its threshold vetoes the candidate
    (excess = the face's), however well the torso (clothes) matches. `topk` {model: k}: models listed
    score by the mean of their k nearest bank embeddings instead of the bank mean (FeatureBank.similarity)."""
    topk = topk or {}
    s = Score()
    parts = []
    if use_face and face_vec is not None and bank.face_mean is not None and bank.face_model in thresholds:
        s.face = bank.similarity('face', face_vec, topk.get(bank.face_model, 0))
        parts.append(s.face - thresholds[bank.face_model])
    if use_torso and torso_vec is not None and bank.torso_mean is not None and bank.torso_model in thresholds:
        s.torso = bank.similarity('torso', torso_vec, topk.get(bank.torso_model, 0))
        parts.append(s.torso - thresholds[bank.torso_model])
    if parts:
        s.excess = max(parts)
        if math.isfinite(s.face) and s.face - thresholds[bank.face_model] < -face_veto:
            s.excess = s.face - thresholds[bank.face_model]
    return s


def decide(scores: Sequence[Score], margin: float) -> Decision:
    """Accept the best-scoring candidate if it is above its threshold and `margin` ahead of the second best
    (a candidate without embeddings this frame does not count as second best)."""
    valid = [(s.excess, i) for i, s in enumerate(scores) if s.valid]
    if not valid:
        return Decision(-1, list(scores), 'no candidate with embeddings')
    valid.sort(reverse=True)
    best, bi = valid[0]
    if best < 0:
        return Decision(-1, list(scores), 'best candidate below threshold (%.3f)' % best)
    if len(valid) > 1 and best - valid[1][0] < margin:
        return Decision(-1, list(scores), 'ambiguous: two candidates within the margin (%.3f vs %.3f)'
                        % (best, valid[1][0]))
    return Decision(bi, list(scores), 'accepted (excess %.3f)' % best)
