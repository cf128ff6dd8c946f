"""The objective of an extended walk model: eq. (1)-(2) for the paper's attributes plus extensions.

:class:`ExtendedObjective` is :class:`~walkfit.fitting.objective.WalkObjective` for the search
vectors of a :class:`walkfit.extensions.ModelSpec` (the paper's 14 numbers, then the chosen
extensions' components): the same sampled frames, joints, weights and penalties, with the bounds
and neighbour steps of the model. Extended walks move joints sideways (a torso roll, the pelvis
sway), so the x coordinates are compared frame by frame too.
"""
from __future__ import annotations

import numpy as np

from walkfit.errors import InputError
from walkfit.extensions import PAPER_MODEL, ModelSpec
from walkfit.fitting.objective import DEFAULT_SAMPLING_PERIOD, WalkObjective
from walkfit.generator import generate_positions, root_relative_chunks
from walkfit.validation import check_instance


class ExtendedObjective(WalkObjective):
    """Eq. (1)-(2) against a reference walk for the search vectors of a model with extensions.

    Parameters
    ----------
    reference : ReferenceWalk
    model : ModelSpec, default the paper's
        Which extensions the vectors carry after the paper's 14 numbers.
    weights, sampling_period
        As for :class:`~walkfit.fitting.objective.WalkObjective`.

    Attributes
    ----------
    model : ModelSpec
    lower, upper : ndarray, shape (model.dim,)
        Table 1's box, then the components' ranges.
    steps : ndarray, shape (model.dim,)
        The neighbour steps of the searches (Table 1's, then the components').

    Examples
    --------
    >>> from walkfit.fitting.synthetic import synthetic_reference
    >>> ref = synthetic_reference(seed=0)
    >>> f = ExtendedObjective(ref, ModelSpec(["arm_lag"]))
    >>> x = np.append(ref.hidden_vector, 0.0)
    >>> f(x), f.lower.shape
    (0.0, (15,))
    """

    def __init__(self, reference, model: ModelSpec = PAPER_MODEL, weights=None,
                 sampling_period: int = DEFAULT_SAMPLING_PERIOD):
        self.model = check_instance(model, "model", ModelSpec)
        super().__init__(reference, weights=weights, sampling_period=sampling_period)
        self.lower, self.upper = model.bounds(self.leg_length)
        self.steps = model.steps
        self._width = self.upper - self.lower
        self._lower_list, self._upper_list = self.lower.tolist(), self.upper.tolist()
        self._target_xyz = np.ascontiguousarray(self._target.transpose(2, 0, 1).reshape(3, -1))
        self._w_xyz = np.ascontiguousarray(self._w_coords.transpose(2, 0, 1).reshape(3, -1))

    def _as_batch(self, x):
        X = np.asarray(x, dtype=float)
        single = X.ndim == 1
        X = np.atleast_2d(X)
        if X.ndim != 2 or X.shape[1] != self.model.dim:
            raise InputError(f"x must have shape ({self.model.dim},) or (B, {self.model.dim}) for "
                             f"{self.model!r}, got {np.shape(x)}")
        return X, single

    def _positions(self, X):
        return generate_positions(self.model.full_vectors(X), self.phase_frames, self.skeleton,
                                  frames=self._frames_key, joints=self._joints_key)

    def _weighted_sums(self, X):
        if getattr(self, "model", PAPER_MODEL).is_paper:
            return super()._weighted_sums(X)
        n = X.shape[0]
        out = np.empty(n)
        unreachable = np.empty(n, dtype=bool)
        for b0, b1, xyz, bad in root_relative_chunks(self.model.full_vectors(X), self.phase_frames,
                                                     self.skeleton, frames=self._frames_key,
                                                     joints=self._rel_joints_key):
            unreachable[b0:b1] = bad
            diff = np.empty((b1 - b0, 3, xyz.shape[1]))
            np.subtract(xyz.transpose(2, 0, 1), self._target_xyz, out=diff)
            diff *= diff
            diff *= self._w_xyz
            out[b0:b1] = diff.reshape(b1 - b0, -1).sum(axis=1)
        return out, unreachable

    def default_vector(self) -> np.ndarray:
        """The default attributes for the reference's skeleton, every extension neutral."""
        model = getattr(self, "model", PAPER_MODEL)
        return model.default_vector(self.skeleton)

    def __repr__(self) -> str:
        return (f"ExtendedObjective({self.reference.name!r}, {self.model!r}, "
                f"sampling_period={self.sampling_period}, nfev={self.nfev})")
