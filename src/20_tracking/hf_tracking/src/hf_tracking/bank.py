"""Target feature bank: face and torso embeddings of the registered person (ROS-free).

The bank remembers which embedding models made it (`face_model`, `torso_model`) and their dimensions; a bank
is compared only with embeddings of the same model, and loading a bank made with another model is rejected.
Files are numpy `.npz` archives written atomically (temporary file in the same folder, fsync, os.replace), with
a format tag, the sample counts and a SHA-256 of the arrays so a truncated or edited file is detected.
"""
import hashlib
import json
import os
import tempfile
import zipfile
from typing import Optional

import numpy as np

FORMAT = 'hf_tracking.bank/1'


class BankError(ValueError):
    """A bank file or bank content that cannot be used; the message says why."""


def check_embedding(vec, dim: Optional[int] = None):
    """Return the embedding as L2-normalised float32, or (None, reason) for an unusable one."""
    if vec is None:
        return None, 'missing'
    v = np.asarray(vec, np.float32).ravel()
    if v.size == 0:
        return None, 'empty'
    if dim is not None and v.size != dim:
        return None, 'length %d, expected %d' % (v.size, dim)
    if not np.all(np.isfinite(v)):
        return None, 'not finite'
    n = float(np.linalg.norm(v))
    if n < 1e-6:
        return None, 'all zeros'
    return v / n, ''


def _digest(face, torso):
    h = hashlib.sha256()
    h.update(np.ascontiguousarray(face, np.float32).tobytes())
    h.update(np.ascontiguousarray(torso, np.float32).tobytes())
    return h.hexdigest()


class FeatureBank:
    """Face and torso embeddings (rows, L2-normalised) plus the model names and viewpoint bins."""

    def __init__(self, face=None, torso=None, face_model='', torso_model='', face_bins=None, torso_bins=None,
                 meta=None):
        self.face = np.zeros((0, 0), np.float32) if face is None else np.asarray(face, np.float32)
        self.torso = np.zeros((0, 0), np.float32) if torso is None else np.asarray(torso, np.float32)
        if self.face.ndim != 2 or self.torso.ndim != 2:
            raise BankError('bank embeddings must be 2-D arrays (samples x dim)')
        self.face_model = face_model if len(self.face) else ''
        self.torso_model = torso_model if len(self.torso) else ''
        self.face_bins = np.asarray(face_bins if face_bins is not None else [-1] * len(self.face), np.int16)
        self.torso_bins = np.asarray(torso_bins if torso_bins is not None else [-1] * len(self.torso), np.int16)
        if self.face_bins.ndim != 1 or self.torso_bins.ndim != 1 or len(self.face_bins) != len(self.face) or \
                len(self.torso_bins) != len(self.torso):
            raise BankError('bank viewpoint bins do not match the sample counts')
        for name, arr in (('face', self.face), ('torso', self.torso)):
            if len(arr) and not np.all(np.isfinite(arr)):
                raise BankError('bank %s embeddings contain NaN/inf' % name)
            if len(arr) and np.any(np.linalg.norm(arr, axis=1) < 1e-6):
                raise BankError('bank %s embeddings contain all-zero rows' % name)
        if len(self.face) and not self.face_model:
            raise BankError('bank has face embeddings but no face_model name')
        if len(self.torso) and not self.torso_model:
            raise BankError('bank has torso embeddings but no torso_model name')
        self.meta = dict(meta or {})
        self._face_mean = self._mean(self.face)
        self._torso_mean = self._mean(self.torso)

    @staticmethod
    def _mean(arr):
        if not len(arr):
            return None
        m = arr.mean(axis=0)
        n = float(np.linalg.norm(m))
        return m / n if n > 1e-9 else None

    @property
    def face_dim(self):
        return int(self.face.shape[1]) if len(self.face) else 0

    @property
    def torso_dim(self):
        return int(self.torso.shape[1]) if len(self.torso) else 0

    def similarity(self, part: str, vec: np.ndarray, topk: int = 0) -> float:
        """Cosine similarity of a unit vector to the bank's `part` ('face' | 'torso'): to the bank mean
        (topk 0, the paper's rule), or the mean of the `topk` highest cosines to the single bank embeddings.
        The k-nearest score compares a view with the views of the bank most like it (a back with the
        registration's backs) instead of with the 360-degree average, which lies between all views."""
        if topk <= 0:
            mean = self._face_mean if part == 'face' else self._torso_mean
            return float(np.dot(mean, vec))
        arr = self.face if part == 'face' else self.torso
        cos = arr @ vec
        k = min(int(topk), len(cos))
        return float(np.partition(cos, len(cos) - k)[len(cos) - k:].mean())

    @property
    def face_mean(self):
        return self._face_mean

    @property
    def torso_mean(self):
        return self._torso_mean

    @property
    def empty(self):
        return len(self.face) == 0 and len(self.torso) == 0

    def __repr__(self):
        return 'FeatureBank(face %d x %d %r, torso %d x %d %r)' % (
            len(self.face), self.face_dim, self.face_model, len(self.torso), self.torso_dim, self.torso_model)

    # ---------------------------------------------------------------- persistence
    def save(self, path: str) -> str:
        """Write atomically; returns the absolute path. Raises BankError on failure."""
        if self.empty:
            raise BankError('refusing to save an empty bank')
        path = os.path.abspath(os.path.expanduser(path))
        folder = os.path.dirname(path) or '.'
        try:
            os.makedirs(folder, exist_ok=True)
            header = dict(format=FORMAT, face_model=self.face_model, torso_model=self.torso_model,
                          face_samples=len(self.face), torso_samples=len(self.torso), face_dim=self.face_dim,
                          torso_dim=self.torso_dim, sha256=_digest(self.face, self.torso), meta=self.meta)
            fd, tmp = tempfile.mkstemp(prefix='.bank-', suffix='.npz.tmp', dir=folder)
            try:
                with os.fdopen(fd, 'wb') as f:
                    np.savez(f, header=np.array(json.dumps(header)), face=self.face, torso=self.torso,
                             face_bins=self.face_bins, torso_bins=self.torso_bins)
                    f.flush()
                    os.fsync(f.fileno())
                os.replace(tmp, path)
            except BaseException:
                if os.path.exists(tmp):
                    os.unlink(tmp)
                raise
        except OSError as err:
            raise BankError('cannot save the bank to %s: %s' % (path, err))
        return path

    @classmethod
    def load(cls, path: str, face_model: Optional[str] = None, torso_model: Optional[str] = None):
        """Load and validate. `face_model` / `torso_model`, when given, must match the bank's models.
        Raises BankError with the reason (missing, truncated, not a bank, another model)."""
        path = os.path.abspath(os.path.expanduser(path))
        if not os.path.isfile(path):
            raise BankError('bank file %s does not exist' % path)
        try:
            with np.load(path, allow_pickle=False) as z:
                names = set(z.files)
                need = {'header', 'face', 'torso', 'face_bins', 'torso_bins'}
                if not need <= names:
                    raise BankError('%s is not a feature bank (missing %s)' % (path, ', '.join(sorted(need - names))))
                header = json.loads(str(z['header']))
                face, torso = z['face'], z['torso']
                face_bins, torso_bins = z['face_bins'], z['torso_bins']
        except BankError:
            raise
        except (zipfile.BadZipFile, EOFError, ValueError, OSError, KeyError) as err:
            raise BankError('cannot read bank %s (truncated or not a bank file): %s' % (path, err))
        # shapes and kinds before any arithmetic: a crafted file (strings, 3-D arrays, bins of another length)
        # is a BankError with the reason, never a ValueError/TypeError that would end the node
        for name, arr, kind in (('face', face, 'f'), ('torso', torso, 'f'), ('face_bins', face_bins, 'iu'),
                                ('torso_bins', torso_bins, 'iu')):
            if arr.dtype.kind not in kind:
                raise BankError('%s: %s has dtype %s (expected %s)' % (path, name, arr.dtype,
                                                                       'float' if kind == 'f' else 'integer'))
        if face_bins.ndim != 1 or torso_bins.ndim != 1 or len(face_bins) != len(face) or \
                len(torso_bins) != len(torso):
            raise BankError('%s: viewpoint bins do not match the sample counts' % path)
        if not isinstance(header, dict) or header.get('format') != FORMAT:
            raise BankError('%s: unknown bank format %r (expected %r)'
                            % (path, header.get('format') if isinstance(header, dict) else header, FORMAT))
        if face.ndim != 2 or torso.ndim != 2 or len(face) != header.get('face_samples') or \
                len(torso) != header.get('torso_samples'):
            raise BankError('%s: sample counts do not match the header (truncated?)' % path)
        if (len(face) and face.shape[1] != header.get('face_dim')) or \
                (len(torso) and torso.shape[1] != header.get('torso_dim')):
            raise BankError('%s: embedding dimensions do not match the header' % path)
        if _digest(face, torso) != header.get('sha256'):
            raise BankError('%s: checksum mismatch (file corrupted or edited)' % path)
        bank = cls(face, torso, header.get('face_model', ''), header.get('torso_model', ''), face_bins, torso_bins,
                   header.get('meta'))
        bank.check_models(face_model, torso_model, where=path)
        return bank

    def check_models(self, face_model=None, torso_model=None, where='bank'):
        if face_model and self.face_model and face_model != self.face_model:
            raise BankError('%s was made with face model %r, but the embeddings now come from %r'
                            % (where, self.face_model, face_model))
        if torso_model and self.torso_model and torso_model != self.torso_model:
            raise BankError('%s was made with torso model %r, but the embeddings now come from %r'
                            % (where, self.torso_model, torso_model))
