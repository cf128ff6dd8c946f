"""The objective of the fit: the paper's eq. (1)-(2), in metres squared.

For an attribute vector ``A`` (the 14-vector, :data:`walkfit.attributes.VECTOR_NAMES`)::

    f(A) = sum_{i = 0, s, 2s, ... < n} d(P_A[i], M[i])                                   (1)
    d(p, q) = w_head |head|^2 + w_elbows (|l_elbow|^2 + |r_elbow|^2) + w_wrists (...)
              + w_ankles (...) + w_feet (|l_toe|^2 + |r_toe|^2)                            (2)

``P_A`` is the procedural walk of ``A`` (:func:`walkfit.generator.generate_positions`), ``M`` the
reference cycle, ``n = min(cycle length, reference length)``, ``s`` the sampling period (12 frames
at 120 fps, about 10 samples per second) and each ``|joint|`` the distance in metres between that
joint's positions in ``p`` and ``q``, both taken **relative to the root** (HumanoidRoot). The head
point is the ``head_top`` end site, the foot point the toe-base end site (``l_toe``/``r_toe``).
Units: m^2. Default weights: head 1, elbows 1, wrists 2, ankles 2, feet 1 (the paper gives wrists
and ankles larger weights, without numbers).

**Penalties.** Outside Table 1's box (:func:`walkfit.attributes.bounds` for the reference's leg
length) the objective is ``PENALTY * (2 + dist)``, ``dist`` the sum over components of the distance
outside the range divided by the range's width; the generator is not run for such vectors. Inside
the box, a vector that the generator flags unreachable (a reach was clamped) gets
``PENALTY + min(f, PENALTY)``. With ``PENALTY = 1e6`` m^2, far above any real fit (a few m^2 at
most), an out-of-range vector never beats an in-range one, and an unreachable one never beats a
reachable one, while both still grow with how far they are from being valid.
"""
from __future__ import annotations

import math

import numpy as np
import pandas as pd

from walkfit.attributes import VECTOR_NAMES, bounds, default_attributes
from walkfit.errors import InputError
from walkfit.generator import generate_positions, root_relative_chunks
from walkfit.reference import ReferenceWalk
from walkfit.skeleton import limb_lengths
from walkfit.validation import check_array, check_instance, check_integer, check_scalar

#: Joint groups of eq. (2) and their LOA1 joints.
GROUP_JOINTS: dict = {
    "head": ("head_top",),
    "elbows": ("l_elbow", "r_elbow"),
    "wrists": ("l_wrist", "r_wrist"),
    "ankles": ("l_ankle", "r_ankle"),
    "feet": ("l_toe", "r_toe"),
}
#: Group names, in eq. (2)'s order.
GROUPS: tuple[str, ...] = tuple(GROUP_JOINTS)
#: Default weights w1..w5 (wrists and ankles heavier).
DEFAULT_WEIGHTS: dict = {"head": 1.0, "elbows": 1.0, "wrists": 2.0, "ankles": 2.0, "feet": 1.0}
#: The penalty scale, m^2 (see the module docstring).
PENALTY: float = 1e6
#: Default sampling period, frames.
DEFAULT_SAMPLING_PERIOD: int = 12


def _weights(weights) -> dict:
    out = dict(DEFAULT_WEIGHTS)
    if weights is None:
        return out
    if isinstance(weights, dict):
        unknown = set(weights) - set(GROUPS)
        if unknown:
            raise InputError(f"weights: unknown joint group(s) {sorted(unknown)}; "
                             f"allowed {list(GROUPS)}")
        out.update(weights)
    else:
        vals = list(check_array(weights, "weights").ravel())
        if len(vals) != len(GROUPS):
            raise InputError(f"weights must be a dict by group or {len(GROUPS)} numbers "
                             f"{list(GROUPS)}, got {weights!r}")
        out = dict(zip(GROUPS, vals))
    for g, w in out.items():
        out[g] = check_scalar(w, f"weights[{g!r}]", min_val=0)
    if sum(out.values()) <= 0:
        raise InputError(f"weights must not all be 0, got {out}")
    return out


class WalkObjective:
    """Eq. (1)-(2) against a reference walk, for one vector or a batch; counts evaluations.

    Parameters
    ----------
    reference : ReferenceWalk
        The target cycle; its skeleton and phase frames drive the generator.
    weights : dict or sequence of 5 floats, optional
        Weights by group (``'head', 'elbows', 'wrists', 'ankles', 'feet'``), each >= 0; a dict
        may give only some (the rest keep :data:`DEFAULT_WEIGHTS`).
    sampling_period : int, default 12
        s in eq. (1), >= 1.

    Attributes
    ----------
    nfev : int
        Candidates evaluated by ``__call__`` so far (a batch of B counts B; out-of-box candidates
        count too). :meth:`breakdown` and :meth:`rms_cm` do not count.
    penalty : float
        :data:`PENALTY`: values at or above it are penalties.
    frames : ndarray of int, shape (K,)
        The sampled frames ``0, s, 2s, ... < n``.
    lower, upper : ndarray, shape (14,)
        Table 1's box for the reference's leg length.

    Examples
    --------
    >>> from walkfit.fitting.synthetic import synthetic_reference
    >>> ref = synthetic_reference(seed=0)
    >>> f = WalkObjective(ref)
    >>> f(ref.hidden_vector)
    0.0
    >>> f(np.stack([ref.hidden_vector, f.default_vector()])).shape, f.nfev
    ((2,), 3)
    """

    def __init__(self, reference, weights=None, sampling_period: int = DEFAULT_SAMPLING_PERIOD):
        check_instance(reference, "reference", ReferenceWalk)
        sampling_period = check_integer(sampling_period, "sampling_period (frames)", min_val=1)
        self.reference = reference
        self.skeleton = reference.skeleton
        self.phase_frames = reference.phase_frames
        self.sampling_period = int(sampling_period)
        self.weights = _weights(weights)
        self.leg_length = limb_lengths(self.skeleton).leg_length
        self.lower, self.upper = bounds(self.leg_length)
        self.penalty = PENALTY
        n = min(self.phase_frames.cycle_frames, reference.n_frames)
        self.frames = np.arange(0, n, self.sampling_period)
        names = [j for g in GROUPS for j in GROUP_JOINTS[g]]
        self.joint_names = tuple(names)
        self._group_of = np.array([g for g in GROUPS for _ in GROUP_JOINTS[g]])
        self._joints = np.concatenate([[self.skeleton.index("HumanoidRoot")],
                                       self.skeleton.indices(names)])
        # hashable copies: the generator caches its frame tables by them
        self._frames_key = tuple(int(i) for i in self.frames)
        self._joints_key = tuple(int(j) for j in self._joints)
        ref = reference.positions[self.frames][:, self._joints]
        self._target = np.ascontiguousarray(ref[:, 1:] - ref[:, :1])  # (K, 9, 3) root-relative
        self._w = np.array([self.weights[g] for g in self._group_of])  # (9,)
        # the weight of every coordinate, laid out like the target: (K, 9, 3)
        self._w_coords = np.ascontiguousarray(
            np.broadcast_to(self._w[None, :, None], self._target.shape))
        # the fast path (_weighted_sums): heights and forward coordinates from the generator,
        # relative to the root, laid out (B, 2 (y, z), K * 9) with (frame, joint) order inside;
        # the x coordinates relative to the root are the same for every vector (each joint keeps
        # its rest x), so their weighted squares are one constant
        K = len(self.frames)
        self._rel_joints_key = self._joints_key[1:]
        self._target_yz = np.ascontiguousarray(self._target[..., 1:].transpose(2, 0, 1)
                                               .reshape(2, K * len(names)))
        self._w_yz = np.ascontiguousarray(self._w_coords[..., 1:].transpose(2, 0, 1)
                                          .reshape(2, K * len(names)))
        pos, _ = self._positions(self.default_vector()[None])
        dx = pos[0, :, 1:, 0] - pos[0, :, :1, 0] - self._target[..., 0]
        self._x_term = float(np.sum(self._w_coords[..., 0] * dx * dx))
        self._width = self.upper - self.lower
        self._lower_list, self._upper_list = self.lower.tolist(), self.upper.tolist()
        self.nfev = 0

    # -- evaluation ------------------------------------------------------------------------
    def _as_batch(self, x):
        X = np.asarray(x, dtype=float)
        single = X.ndim == 1
        X = np.atleast_2d(X)
        if X.ndim != 2 or X.shape[1] != len(VECTOR_NAMES):
            raise InputError(f"x must have shape (14,) or (B, 14), got {np.shape(x)}")
        return X, single

    def box_distance(self, x) -> np.ndarray:
        """Normalised distance outside Table 1's box, 0 inside.

        Parameters
        ----------
        x : array_like, shape (14,) or (B, 14)

        Returns
        -------
        ndarray, shape () or (B,)
            Sum over components of the distance outside the range divided by its width.
        """
        X, single = self._as_batch(x)
        out = (np.maximum(self.lower - X, 0.0) + np.maximum(X - self.upper, 0.0)) / self._width
        d = np.where(np.isfinite(X), out, np.inf).sum(axis=1)
        return d[0] if single else d

    def _squared(self, X):
        """Squared distances (B, K, 9) for rows of X (all in the box), for the diagnostics."""
        pos, unreachable = self._positions(X)
        diff = pos[:, :, 1:] - pos[:, :, :1]  # relative to the root, (B, K, 9, 3)
        diff -= self._target
        return np.sum(diff * diff, axis=-1), unreachable

    def _positions(self, X):
        """Generated positions (B, K, 10, 3) and unreachable (B,), for rows of X in the box.

        Every row has the same bits whatever the batch it is in, a single row (B = 1) included
        (the generator's one-vector path computes what a batch row does, in the same order);
        :func:`anneal_chains` relies on it.
        """
        return generate_positions(X, self.phase_frames, self.skeleton,
                                  frames=self._frames_key, joints=self._joints_key)

    def _weighted_sums(self, X):
        """Eq. (1) without penalties for rows of X in the box: (B,), and unreachable (B,).

        The generator's root-relative heights and forward coordinates
        (:func:`walkfit.generator.root_relative_chunks`: chunks of at most
        :data:`walkfit.generator.BATCH_CHUNK` rows, batch axis last), each summed while it is in
        cache: minus the target, written transposed into a fresh C-ordered (B, 2, K * 9) array,
        squared and weighted in place and summed along each row of its (B, K * 18) view, plus
        the constant of the x coordinates. The same elements in the same memory order whatever
        B, so a row's sum does not depend on the batch it is in.
        """
        n = X.shape[0]
        out = np.empty(n)
        unreachable = np.empty(n, dtype=bool)
        for b0, b1, yz, bad in root_relative_chunks(X, self.phase_frames, self.skeleton,
                                                    frames=self._frames_key,
                                                    joints=self._rel_joints_key):
            unreachable[b0:b1] = bad
            # a C-ordered output given explicitly: numpy would lay it out like the transposed
            # input, and the row sums would then run in another order (pairwise only along
            # contiguous rows)
            diff = np.empty((b1 - b0, 2, yz.shape[1]))               # (B, 2, K * 9)
            np.subtract(yz.transpose(2, 0, 1), self._target_yz, out=diff)
            diff *= diff
            diff *= self._w_yz
            out[b0:b1] = diff.reshape(b1 - b0, -1).sum(axis=1)
        out += self._x_term
        return out, unreachable

    def _values(self, X):
        """Objective with penalties for a batch (B, 14) -> (B,), without counting."""
        if X.shape[0] == 1:  # one vector: the box test with Python floats is faster
            in_box = all(lo <= v <= hi for v, lo, hi in zip(X[0].tolist(), self._lower_list,
                                                              self._upper_list))  # NaN: outside
            if in_box:
                out, unreachable = self._weighted_sums(X)
                if not unreachable[0] and math.isfinite(out[0]):
                    return out
                return self._penalised(out, unreachable)
        inside = ((X >= self.lower) & (X <= self.upper)).all(axis=1)  # NaN: outside
        if inside.all():
            out, unreachable = self._weighted_sums(X)
        else:
            out = np.empty(X.shape[0])
            outside = ~inside
            dist = self.box_distance(X[outside])
            out[outside] = self.penalty * (2.0 + np.minimum(dist, 1e12))
            if not inside.any():
                return out
            f, unreachable_inside = self._weighted_sums(X[inside])
            out[inside] = f
            unreachable = np.zeros(X.shape[0], dtype=bool)
            unreachable[inside] = unreachable_inside
        return self._penalised(out, unreachable)

    def _penalised(self, out, unreachable):
        """``out`` with the unreachable or non-finite entries replaced by their penalty."""
        bad = unreachable | ~np.isfinite(out)
        if bad.any():
            f = np.nan_to_num(out[bad], nan=self.penalty, posinf=self.penalty)
            out[bad] = self.penalty + np.minimum(f, self.penalty)
        return out

    def __call__(self, x):
        """Objective of one vector (float) or a batch (B,) array; adds B to :attr:`nfev`.

        A single vector goes through the batch code with B = 1, so its value is bit-identical
        to the same row of a batch.
        """
        X, single = self._as_batch(x)
        out = self._values(X)
        self.nfev += X.shape[0]
        return float(out[0]) if single else out

    # -- diagnostics -----------------------------------------------------------------------
    def _single_squared(self, x):
        X, single = self._as_batch(x)
        if not single:
            raise InputError(f"x must have shape (14,), got {np.shape(x)}")
        if self.box_distance(X)[0] > 0:
            raise InputError("x is outside Table 1's attribute box: no breakdown; "
                             f"bounds are {self.lower.tolist()} .. {self.upper.tolist()}")
        sq, _ = self._squared(X)
        return sq[0]  # (K, 9)

    def breakdown(self, x) -> pd.DataFrame:
        """Weighted squared distances per sampled frame and joint group (sums to ``f(x)``).

        Parameters
        ----------
        x : array_like, shape (14,)
            Inside Table 1's box.

        Returns
        -------
        pandas.DataFrame
            Index: the sampled frames (``frame``); columns :data:`GROUPS`; m^2. Penalties are not
            included (an unreachable x shows its clamped pose's distances).
        """
        sq = self._single_squared(x) * self._w
        data = {g: sq[:, self._group_of == g].sum(axis=1) for g in GROUPS}
        return pd.DataFrame(data, index=pd.Index(self.frames, name="frame"))

    def rms_cm(self, x) -> pd.Series:
        """Root-mean-square position error per joint group, in centimetres (unweighted).

        Parameters
        ----------
        x : array_like, shape (14,)

        Returns
        -------
        pandas.Series
            Index :data:`GROUPS` plus ``'all'``: ``100 sqrt(mean |error|^2)`` over the sampled
            frames and the group's joints (root-relative positions).
        """
        sq = self._single_squared(x)
        vals = {g: 100.0 * np.sqrt(sq[:, self._group_of == g].mean()) for g in GROUPS}
        vals["all"] = 100.0 * np.sqrt(sq.mean())
        return pd.Series(vals, name="rms_cm")

    def default_vector(self) -> np.ndarray:
        """The default attributes for the reference's skeleton, shape (14,)."""
        return default_attributes(self.skeleton).to_vector()

    def __repr__(self) -> str:
        return (f"WalkObjective({self.reference.name!r}, sampling_period={self.sampling_period}, "
                f"frames={len(self.frames)}, nfev={self.nfev})")
