"""Re-identification against the feature bank (ROS-free), as in the paper plus safeguards.

Paper: mean of the bank embeddings per part; cosine similarity of a candidate's face and torso embedding to
those means (per model `bank_topk` replaces the mean by the k nearest bank embeddings, see FeatureBank.similarity); score = max(face, torso); the best candidate above the threshold is the target. Thresholds here
are per embedding model (`thresholds: {model: cosine}`), so the score of a candidate is the largest *excess*
over the threshold of its part (with equal thresholds this ranks exactly like max(face, torso)).
Safeguards: the best candidate must beat the second best by `margin`, and (in the tracker) win on
`confirmations` consecutive frames with embeddings before it becomes the target.

Beyond the paper (`reid_mode: online`, OnlineClassifier): the other people around the target show what the
target is not. Per part, an L2-regularised logistic regression separates the bank (the target) from the
embeddings of the other tracks seen since registration; a part's excess becomes P(target) - 0.5 once enough
negatives are known. The paper's cosine stays a floor: a candidate more than `cosine_floor` (default 0) below
the part's threshold keeps its (negative) cosine excess, so a stranger the classifier never saw is not accepted
on the side of a hyperplane it happens to fall on; among those that pass, the classifier ranks and vetoes.
"""
import math
from collections import deque
from dataclasses import dataclass
from typing import Dict, List, Optional, Sequence

import numpy as np
from scipy.optimize import minimize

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
                    use_face=True, use_torso=True, face_veto=math.inf, topk=None, online=None,
                    online_floor=True) -> Score:
    """Score one candidate. Vectors must already be validated (L2-normalised, the bank's model and dim).
    Beyond the paper: a visible face that is more than `face_veto` below its threshold vetoes the candidate
    (excess = the face's), however well the torso (clothes) matches. `topk` {model: k}: models listed
    score by the mean of their k nearest bank embeddings instead of the bank mean (FeatureBank.similarity).
    `online` (OnlineClassifier): a part it has learnt scores P(target) - 0.5 above the cosine floor (anywhere
    with online_floor False)."""
    topk = topk or {}
    s = Score()
    parts = []
    if use_face and face_vec is not None and bank.face_mean is not None and bank.face_model in thresholds:
        s.face = bank.similarity('face', face_vec, topk.get(bank.face_model, 0))
        ex = s.face - thresholds[bank.face_model]
        parts.append(online.excess('face', face_vec, ex, online_floor) if online is not None else ex)
    if use_torso and torso_vec is not None and bank.torso_mean is not None and bank.torso_model in thresholds:
        s.torso = bank.similarity('torso', torso_vec, topk.get(bank.torso_model, 0))
        ex = s.torso - thresholds[bank.torso_model]
        parts.append(online.excess('torso', torso_vec, ex, online_floor) if online is not None else ex)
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


def _logistic_fit(X, y, sample_weight, l2, w0=None):
    """Weights (dim + 1, bias last) of an L2-regularised logistic regression, by L-BFGS (scipy)."""
    # float32 products (the embeddings' precision), float64 parameters for L-BFGS
    Xb = np.hstack([X, np.ones((len(X), 1), X.dtype)]).astype(np.float32)
    sw = sample_weight / sample_weight.sum()
    ys = np.where(y > 0, 1.0, -1.0)
    reg = np.full(Xb.shape[1], l2)
    reg[-1] = 0.0                             # the bias is not shrunk

    def f(w):
        z = ys * (Xb @ w.astype(np.float32)).astype(np.float64)
        loss = np.logaddexp(0.0, -z)
        g = -ys * sw * (1.0 / (1.0 + np.exp(np.clip(z, -50, 50))))
        return float(sw @ loss + 0.5 * np.dot(reg * w, w)), (Xb.T @ g.astype(np.float32)).astype(np.float64) + reg * w

    w0 = np.zeros(Xb.shape[1]) if w0 is None or len(w0) != Xb.shape[1] else w0
    res = minimize(f, w0, jac=True, method='L-BFGS-B', options={'maxiter': 100})
    return res.x


class OnlineClassifier:
    """Target vs. the others, per part ('face', 'torso'), learnt online from the embeddings the tracker sees.

    Positives: the bank (fixed: the registration is the only ground truth the robot has) plus, when
    `update_positives`, embeddings of the confirmed target (appearance check passed) in a ring of the bank's
    size. Negatives: embeddings of other tracks seen beside the confirmed target (or beside the subject during
    registration), in a ring of `max_negatives` per part. Refit (L-BFGS, warm-started) at most every
    `refit_period` s when something new arrived; the classes are weighted to equal total weight."""

    def __init__(self, l2=0.01, min_negatives=5, max_negatives=300, refit_period=0.5, cosine_floor=0.0,
                 update_positives=True):
        self.l2, self.min_negatives, self.max_negatives = float(l2), int(min_negatives), int(max_negatives)
        self.refit_period, self.cosine_floor = float(refit_period), float(cosine_floor)
        self.update_positives = bool(update_positives)
        self.bank_pos: Dict[str, np.ndarray] = {}
        self.pos: Dict[str, deque] = {}
        self.neg: Dict[str, deque] = {}
        self.w: Dict[str, np.ndarray] = {}
        self.dirty: Dict[str, bool] = {}
        self.last_fit = -math.inf
        self.fits = 0

    def set_bank(self, bank, keep_negatives=True):
        """New positives from `bank`; negatives of another dimension (another model) are dropped."""
        self.bank_pos, self.w = {}, {}
        for part, arr in (('face', bank.face), ('torso', bank.torso)):
            if len(arr):
                self.bank_pos[part] = np.asarray(arr, np.float32)
                self.pos[part] = deque(maxlen=len(arr))
                dim = arr.shape[1]
                old = self.neg.get(part, ()) if keep_negatives else ()
                self.neg[part] = deque((v for v in old if len(v) == dim), maxlen=self.max_negatives)
                self.dirty[part] = True
        for part in list(self.neg):
            if part not in self.bank_pos and not keep_negatives:
                del self.neg[part]

    def add_negative(self, part, vec):
        q = self.neg.setdefault(part, deque(maxlen=self.max_negatives))
        q.append(np.asarray(vec, np.float32))
        self.dirty[part] = True

    def add_positive(self, part, vec):
        if self.update_positives and part in self.pos:
            self.pos[part].append(np.asarray(vec, np.float32))
            self.dirty[part] = True

    def fit(self, stamp):
        """Refit the parts with new samples (at most every refit_period s)."""
        if stamp - self.last_fit < self.refit_period:
            return
        for part, bank in self.bank_pos.items():
            neg = [v for v in self.neg.get(part, ()) if len(v) == bank.shape[1]]
            if not self.dirty.get(part) or len(neg) < self.min_negatives:
                continue
            P = np.vstack([bank] + ([np.array(self.pos[part])] if self.pos.get(part) else []))
            N = np.array(neg)
            X = np.vstack([P, N])
            y = np.r_[np.ones(len(P)), np.zeros(len(N))]
            sw = np.r_[np.full(len(P), 0.5 / len(P)), np.full(len(N), 0.5 / len(N))]
            self.w[part] = _logistic_fit(X, y, sw, self.l2, self.w.get(part))
            self.dirty[part] = False
            self.fits += 1
        self.last_fit = stamp

    def trained(self, part):
        return part in self.w

    def prob(self, part, vec) -> float:
        """P(target) of one embedding, NaN while the part has no classifier."""
        w = self.w.get(part)
        if w is None or len(vec) != len(w) - 1:
            return NAN
        z = float(np.dot(w[:-1], vec) + w[-1])
        return 1.0 / (1.0 + math.exp(-max(min(z, 50.0), -50.0)))

    def excess(self, part, vec, cosine_excess, floor=True) -> float:
        """The part's excess: P(target) - 0.5 when learnt and (`floor`) the cosine is within cosine_floor of its
        threshold, else the paper's cosine excess."""
        p = self.prob(part, vec)
        if not math.isfinite(p) or (floor and cosine_excess < -self.cosine_floor):
            return cosine_excess
        return p - 0.5
