"""The objective of the fit: the paper's eq. (1)-(2), in metres squared.

For an attribute vector ``A`` (the 14-vector, :data:`walkfit.walk.VECTOR_NAMES`)::

    f(A) = sum_{i = 0, s, 2s, ... < n} d(P_A[i], M[i])                                   (1)
    d(p, q) = w_head |head|^2 + w_elbows (|l_elbow|^2 + |r_elbow|^2) + w_wrists (...)
              + w_ankles (...) + w_feet (|l_toe|^2 + |r_toe|^2)                            (2)

``P_A`` is the procedural walk of ``A`` (:func:`walkfit.walk.generate_positions`), ``M`` the
reference cycle, ``n = min(cycle length, reference length)``, ``s`` the sampling period (12 frames
at 120 fps, about 10 samples per second) and each ``|joint|`` the distance in metres between that
joint's positions in ``p`` and ``q``, both taken **relative to the root** (HumanoidRoot). The head
point is the ``head_top`` end site, the foot point the toe-base end site (``l_toe``/``r_toe``).
Units: m^2. Default weights: head 1, elbows 1, wrists 2, ankles 2, feet 1 (the paper gives wrists
and ankles larger weights, without numbers).

**The reach.** Where a leg cannot reach the target the walk asks for, the generator clamps the
reach and flags the vector unreachable (:mod:`walkfit.walk._generator`); how far it had to clamp, in
metres, is the vector's *reach excess* ``e(A)`` (0 exactly when it is reachable, continuous in
``A``: :meth:`WalkObjective.reach_excess`). How it enters the objective is the option ``reach``:

``'continuous'`` (the default)
    ``f(A) = eq. (1) on the clamped pose + REACH_WEIGHT * e(A)^2``: equal to eq. (1) wherever
    ``A`` is reachable, continuous (and smooth to first order) across the edge of reach, growing
    with how much was clamped. It is a sum of squares, ``sum r_i^2`` of :meth:`~WalkObjective.residuals`.
    A walk that cannot be realised never wins because every search of :mod:`walkfit.fitting`
    reports the best *reachable* vector it evaluated (:func:`walkfit.fitting._evaluation.evaluate_reach`).
``'penalty'``
    the cliff: an unreachable vector gets ``PENALTY + min(f, PENALTY)``, so it loses against every
    reachable one by its value alone.

**The model.** By default the vector is the paper's 14 attributes. With ``model`` (a
:class:`walkfit.walk.ModelSpec`) it is the paper's 14 followed by the chosen extensions'
components (:mod:`walkfit.walk._extensions`); the box and the neighbour steps are then the model's
(Table 1's, then the components' ranges and steps), and, since extended walks move joints
sideways (a torso roll, the pelvis sway), the x coordinates are compared frame by frame too (in
the paper's walk each joint keeps its rest x, so their term is one constant). Every search of
:mod:`walkfit.fitting` works on either: they take the box and the steps from the objective.

Outside the box (Table 1's, :func:`walkfit.walk.bounds` for the reference's leg length, or
the model's) the objective is ``PENALTY * (2 + dist)`` in both, ``dist`` the sum over components
of the distance outside the range divided by the range's width; the generator is not run for
such vectors. With ``PENALTY = 1e6`` m^2, far above any real fit (a few m^2 at most), an
out-of-range vector never beats an in-range one, and with ``reach='penalty'`` an unreachable one
never beats a reachable one.
"""
from __future__ import annotations

import math
import warnings

import numpy as np
import pandas as pd

from walkfit._validation import check_array, check_instance, check_integer, check_option, check_scalar
from walkfit.errors import InputError, SearchWarning
from walkfit.mocap._reference import ReferenceWalk
from walkfit.walk._extensions import PAPER_MODEL, ModelSpec
from walkfit.walk._generator import generate_positions, root_relative_chunks
from walkfit.walk._skeleton import limb_lengths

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
#: Fewest sampled frames of a cycle that make a fit meaningful: fewer, and a
#: :class:`~walkfit.errors.SearchWarning` says so (a walk is not told from one or two poses).
MIN_SAMPLED_FRAMES: int = 3
#: How the reach enters the objective (see the module docstring): the first is the default.
REACH_MODES: tuple[str, ...] = ("continuous", "penalty")
#: Weight of the squared reach excess in the continuous objective (m^2 of objective per m^2 of
#: clamped length). 1 cm clamped costs 1 m^2, twice a good fit's whole objective, so a search does
#: not linger beyond the edge; the least-squares optimum of the continuous objective lies within a
#: fraction of a millimetre of clamping (docs/FITTING.md, "The reach").
REACH_WEIGHT: float = 1e4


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
        s in eq. (1), >= 1; a period that samples fewer than :data:`MIN_SAMPLED_FRAMES` frames
        of the cycle gives a :class:`~walkfit.errors.SearchWarning`.
    reach : {'continuous', 'penalty'}, default 'continuous'
        How a clamped reach enters the objective (the module docstring).
    model : ModelSpec, optional
        The walk model whose search vectors ``x`` are (default the paper's: the 14 attributes).

    Attributes
    ----------
    model : ModelSpec
    nfev : int
        Candidates evaluated by ``__call__`` so far (a batch of B counts B; out-of-box candidates
        count too). :meth:`breakdown` and :meth:`rms_cm` do not count.
    penalty : float
        :data:`PENALTY`: values at or above it are penalties.
    frames : ndarray of int, shape (K,)
        The sampled frames ``0, s, 2s, ... < n``.
    lower, upper : ndarray, shape (D,)
        The box: Table 1's for the reference's leg length (D = 14 attributes), then the model's
        components' ranges (D = ``model.dim``).
    steps : ndarray, shape (D,)
        The neighbour ranges (:data:`walkfit.walk.NEIGHBOUR_STEPS`, then the components'
        steps): the natural scale of each number, which the searches use.
    n_dims : int
        D, the length of a search vector.
    n_residuals : int
        M, the length of :meth:`residuals`.
    reach_weight : float
        :data:`REACH_WEIGHT`: the last residual is ``sqrt(reach_weight)`` times the reach excess.

    Examples
    --------
    >>> from walkfit.mocap._synthetic import synthetic_reference
    >>> ref = synthetic_reference(seed=0)
    >>> f = WalkObjective(ref)
    >>> f(ref.hidden_vector)
    0.0
    >>> f(np.stack([ref.hidden_vector, f.default_vector()])).shape, f.nfev
    ((2,), 3)
    >>> r = f.residuals(f.default_vector())
    >>> r.shape == (f.n_residuals,), bool(np.isclose(np.sum(r ** 2), f(f.default_vector())))
    (True, True)

    With an extension, at its neutral value the walk is the paper's:

    >>> g = WalkObjective(ref, model=ModelSpec(["arm_lag"]))
    >>> g(np.append(ref.hidden_vector, 0.0)), g.n_dims
    (0.0, 15)
    """

    def __init__(self, reference, weights=None, sampling_period: int = DEFAULT_SAMPLING_PERIOD,
                 reach: str = REACH_MODES[0], model: ModelSpec | None = None):
        check_instance(reference, "reference", ReferenceWalk)
        self.model = PAPER_MODEL if model is None else check_instance(model, "model", ModelSpec)
        sampling_period = check_integer(sampling_period, "sampling_period (frames)", min_val=1)
        self.reach = check_option(reach, "reach", REACH_MODES)
        self.reference = reference
        self.skeleton = reference.skeleton
        self.phase_frames = reference.phase_frames
        self.sampling_period = int(sampling_period)
        self.weights = _weights(weights)
        self.leg_length = limb_lengths(self.skeleton).leg_length
        self.lower, self.upper = self.model.bounds(self.leg_length)
        self.steps = np.array(self.model.steps, dtype=float)
        self.reach_weight = REACH_WEIGHT
        self.n_dims = int(self.lower.shape[0])
        self.penalty = PENALTY
        n = min(self.phase_frames.cycle_frames, reference.n_frames)
        self.frames = np.arange(0, n, self.sampling_period)
        if len(self.frames) < MIN_SAMPLED_FRAMES:
            warnings.warn(SearchWarning(
                f"sampling_period = {self.sampling_period} samples {len(self.frames)} frame(s) of "
                f"{reference.name}'s {n}-frame cycle; eq. (1) compares a walk at "
                f">= {MIN_SAMPLED_FRAMES} frames with a sampling period of at most "
                f"{max(1, (n - 1) // (MIN_SAMPLED_FRAMES - 1))}"), stacklevel=2)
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
        # the fast path (_weighted_sums): the generator's coordinates relative to the root, laid
        # out (B, C, K * 9) with (frame, joint) order inside. The paper's walk gives the heights
        # and forward coordinates (C = 2: y, z); its x coordinates relative to the root are the
        # same for every vector (each joint keeps its rest x), so their weighted squares are one
        # constant. An extended walk gives all three (C = 3: x, y, z) and no constant.
        K = len(self.frames)
        self._rel_joints_key = self._joints_key[1:]
        compared = slice(1, None) if self.model.is_paper else slice(None)
        self._target_rel = np.ascontiguousarray(self._target[..., compared].transpose(2, 0, 1)
                                                .reshape(-1, K * len(names)))
        self._w_rel = np.ascontiguousarray(self._w_coords[..., compared].transpose(2, 0, 1)
                                           .reshape(-1, K * len(names)))
        self._x_term = 0.0
        if self.model.is_paper:
            pos, _ = self._positions(self.default_vector()[None])
            dx = pos[0, :, 1:, 0] - pos[0, :, :1, 0] - self._target[..., 0]
            self._x_term = float(np.sum(self._w_coords[..., 0] * dx * dx))
        self._width = self.upper - self.lower
        self._lower_list, self._upper_list = self.lower.tolist(), self.upper.tolist()
        self._sqrt_w_rel = np.sqrt(self._w_rel).ravel()          # (C K 9,) for the residuals
        self.n_residuals = int(self._sqrt_w_rel.size) + 2        # + the x constant + the reach
        self.nfev = 0

    # -- evaluation ------------------------------------------------------------------------
    def _as_batch(self, x):
        X = np.asarray(x, dtype=float)
        single = X.ndim == 1
        X = np.atleast_2d(X)
        if X.ndim != 2 or X.shape[1] != self.n_dims:
            model = "" if self.model.is_paper else f" for {self.model!r}"
            raise InputError(f"x must have shape ({self.n_dims},) or (B, {self.n_dims}){model}, "
                             f"got {np.shape(x)}")
        return X, single

    def _box_name(self) -> str:
        return "Table 1's attribute box" if self.model.is_paper else f"the attribute box of {self.model!r}"

    def _generator_vectors(self, X):
        """Search vectors (B, D) as the generator's: the paper's 14 as they are, else full extended."""
        return X if self.model.is_paper else self.model.full_vectors(X)

    def box_distance(self, x) -> np.ndarray:
        """Normalised distance outside the box (:attr:`lower`, :attr:`upper`), 0 inside.

        Parameters
        ----------
        x : array_like, shape (D,) or (B, D)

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
        return generate_positions(self._generator_vectors(X), self.phase_frames, self.skeleton,
                                  frames=self._frames_key, joints=self._joints_key)

    def _chunks(self, X):
        """The generator's root-relative chunks of X (rows in the box), with the reach excess."""
        return root_relative_chunks(self._generator_vectors(X), self.phase_frames, self.skeleton,
                                    frames=self._frames_key, joints=self._rel_joints_key, reach_excess=True)

    def _chunk_differences(self, yz):
        """A chunk's generated minus target coordinates, a fresh C-ordered (B, C, K * 9) array.

        The C order is given explicitly: numpy would lay the output out like the transposed
        input, and row sums would then run in another order (pairwise only along contiguous rows).
        """
        diff = np.empty((yz.shape[2], yz.shape[0], yz.shape[1]))
        np.subtract(yz.transpose(2, 0, 1), self._target_rel, out=diff)
        return diff

    def _weighted_sums(self, X):
        """Eq. (1) on the clamped poses of rows of X in the box: (B,), unreachable (B,), excess (B,).

        The generator's root-relative heights and forward coordinates (and x, extended)
        (:func:`walkfit.walk._generator.root_relative_chunks`: chunks of at most
        :data:`walkfit.walk._generator.BATCH_CHUNK` rows, batch axis last), each summed while it is in
        cache: minus the target (:meth:`_chunk_differences`), squared and weighted in place and
        summed along each row of its (B, C K 9) view, plus the constant of the x coordinates.
        The same elements in the same memory order whatever B, so a row's sum does not depend
        on the batch it is in.
        """
        n = X.shape[0]
        out, excess = np.empty(n), np.empty(n)
        unreachable = np.empty(n, dtype=bool)
        for b0, b1, yz, bad, clamped in self._chunks(X):
            unreachable[b0:b1], excess[b0:b1] = bad, clamped
            diff = self._chunk_differences(yz)
            diff *= diff
            diff *= self._w_rel
            out[b0:b1] = diff.reshape(b1 - b0, -1).sum(axis=1)
        out += self._x_term
        return out, unreachable, excess

    def _values(self, X):
        """Objective for a batch (B, D) -> (B,), and the reach excess (B,), without counting.

        The excess is NaN for rows outside the box (the generator is not run for them).
        """
        if X.shape[0] == 1:  # one vector: the box test with Python floats is faster
            in_box = all(lo <= v <= hi for v, lo, hi in zip(X[0].tolist(), self._lower_list,
                                                              self._upper_list))  # NaN: outside
            if in_box:
                out, unreachable, excess = self._weighted_sums(X)
                if not unreachable[0] and math.isfinite(out[0]):
                    return out, excess
                return self._penalised(out, unreachable, excess), excess
        inside = ((X >= self.lower) & (X <= self.upper)).all(axis=1)  # NaN: outside
        if inside.all():
            out, unreachable, excess = self._weighted_sums(X)
            return self._penalised(out, unreachable, excess), excess
        out, excess = np.empty(X.shape[0]), np.full(X.shape[0], np.nan)
        outside = ~inside
        dist = self.box_distance(X[outside])
        out[outside] = self.penalty * (2.0 + np.minimum(dist, 1e12))
        if inside.any():
            f, unreachable, excess[inside] = self._weighted_sums(X[inside])
            out[inside] = self._penalised(f, unreachable, excess[inside])
        return out, excess

    def _penalised(self, out, unreachable, excess):
        """``out`` with the reach's term (``reach``) and non-finite entries replaced by penalties."""
        bad = ~np.isfinite(out)
        if self.reach == "continuous":
            if unreachable.any():
                out += self.reach_weight * (excess * excess)
        else:
            bad |= unreachable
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
        out, _ = self._values(X)
        self.nfev += X.shape[0]
        return float(out[0]) if single else out

    def evaluate_reach(self, x):
        """The objective and the reach excess of one vector or a batch; adds B to :attr:`nfev`.

        What the searches call to tell reachable candidates from the others (one generator run
        for both).

        Parameters
        ----------
        x : array_like, shape (D,) or (B, D)

        Returns
        -------
        values : float or ndarray, shape (B,)
            As :meth:`__call__`.
        excess : float or ndarray, shape (B,)
            :meth:`reach_excess` (m): 0 where reachable, NaN outside the box.
        """
        X, single = self._as_batch(x)
        out, excess = self._values(X)
        self.nfev += X.shape[0]
        if single:
            return float(out[0]), float(excess[0])
        return out, excess

    def reach_excess(self, x):
        """How much the generator clamped the legs' reach for ``x``, in metres (not counted).

        The clamped lengths ``|hip-ankle distance - reach|`` summed over both legs and the
        sampled frames, plus how far the reaches of the key frames K1, K2, K3 (checked in closed
        form, whichever frames are sampled) lie outside the IK's limits. 0 exactly where the
        generator flags nothing, continuous in ``x``.

        Parameters
        ----------
        x : array_like, shape (D,) or (B, D)
            Inside the box.

        Returns
        -------
        float or ndarray, shape (B,)
        """
        X, single = self._in_box(x)
        excess = self._weighted_sums(X)[2]
        return float(excess[0]) if single else excess

    def residuals(self, x, with_values: bool = False):
        """The weighted residuals ``r`` of one vector or a batch; adds B to :attr:`nfev`.

        ``sum r^2`` is the continuous objective (``reach='continuous'``) to rounding, and so the
        objective of either kind wherever ``x`` is reachable: ``r`` holds ``sqrt(w_g)`` times
        each sampled joint's root-relative height and forward coordinate minus the target's
        (``2 K 9`` entries, (coordinate, frame, joint) order; ``3 K 9`` with the x coordinates
        for an extended model), then ``sqrt`` of the x coordinates' constant term (0 extended),
        then ``sqrt(REACH_WEIGHT)`` times the reach excess (the last entry: 0 exactly where ``x``
        is reachable).

        Parameters
        ----------
        x : array_like, shape (D,) or (B, D)
            Inside the box.
        with_values : bool, default False
            Also return the objective's values and reach excesses (from the same generator run,
            with the bits :meth:`evaluate_reach` gives).

        Returns
        -------
        r : ndarray, shape (M,) or (B, M)
            ``M`` = :attr:`n_residuals`. A row has the same bits whatever the batch it is in.
        values, excess : float or ndarray, shape (B,)
            Only with ``with_values``.
        """
        X, single = self._in_box(x)
        n = X.shape[0]
        out, values = np.empty((n, self.n_residuals)), np.empty(n)
        excess, unreachable = np.empty(n), np.empty(n, dtype=bool)
        for b0, b1, yz, unreachable[b0:b1], excess[b0:b1] in self._chunks(X):
            diff = self._chunk_differences(yz).reshape(b1 - b0, -1)
            np.multiply(diff, self._sqrt_w_rel, out=out[b0:b1, :-2])
            if with_values:   # the arithmetic of _weighted_sums, in its order
                diff *= diff
                diff *= self._w_rel.reshape(-1)
                values[b0:b1] = diff.sum(axis=1)
        out[:, -2] = math.sqrt(self._x_term)
        np.multiply(excess, math.sqrt(self.reach_weight), out=out[:, -1])
        self.nfev += n
        r = out[0] if single else out
        if not with_values:
            return r
        values += self._x_term
        values = self._penalised(values, unreachable, excess)
        return (r, float(values[0]), float(excess[0])) if single else (r, values, excess)

    def _in_box(self, x):
        """A batch of vectors inside the box, else an InputError naming the first outside."""
        X, single = self._as_batch(x)
        outside = ~((X >= self.lower) & (X <= self.upper)).all(axis=1)
        if outside.any():
            b = int(np.flatnonzero(outside)[0])
            raise InputError(f"x[{b}] is outside {self._box_name()}; bounds are "
                             f"{self.lower.tolist()} .. {self.upper.tolist()}")
        return X, single

    # -- diagnostics -----------------------------------------------------------------------
    def _single_squared(self, x):
        X, single = self._as_batch(x)
        if not single:
            raise InputError(f"x must have shape ({self.n_dims},), got {np.shape(x)}")
        if self.box_distance(X)[0] > 0:
            raise InputError(f"x is outside {self._box_name()}: no breakdown; "
                             f"bounds are {self.lower.tolist()} .. {self.upper.tolist()}")
        sq, _ = self._squared(X)
        return sq[0]  # (K, 9)

    def breakdown(self, x) -> pd.DataFrame:
        """Weighted squared distances per sampled frame and joint group (sums to ``f(x)``).

        Parameters
        ----------
        x : array_like, shape (D,)
            Inside the box.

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
        x : array_like, shape (D,)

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
        """The default attributes for the reference's skeleton, every component neutral, shape (D,)."""
        return self.model.default_vector(self.skeleton)

    def __repr__(self) -> str:
        model = "" if self.model.is_paper else f", model={self.model!r}"
        return (f"WalkObjective({self.reference.name!r}, sampling_period={self.sampling_period}, "
                f"reach={self.reach!r}{model}, frames={len(self.frames)}, nfev={self.nfev})")
