"""What the model misses: a fit's residual, joint group by joint group and frame by frame.

The paper ends by diagnosing its own model (style 4 fits worst because the walk procedure lacks
torso motion). This module makes that diagnosis a measurement. For a reference walk and an
attribute vector (the paper's 14 numbers, or an extended model's: :mod:`walkfit.walk._extensions`):

* :func:`diagnose` gives the error of every objective joint at every frame of the cycle, root
  relative as the objective compares them (a :class:`Diagnosis`), and from it the error per joint
  group and per frame, each split into a **constant offset** (the norm of the mean error, in the
  walker's forward, up and left axes) and a **varying part** (the RMS of what is left); the two
  add in squares: ``rms**2 = constant**2 + varying**2``;
* :func:`rank_extensions` measures what in the model would lower the objective most: for each
  candidate extension, the objective drop a first-order (Gauss-Newton) step predicts when its
  components are freed, and, with ``refit=True``, the drop a fit of the extended model measures;
* :func:`target_gap` measures how far the LOA1 skeleton posed by inverse kinematics
  (:func:`walkfit.mocap.retarget_to_loa1`) lies from the recorded positions the objective compares
  against.

Axes: walkfit's world axes, +Z forward, +Y up, +X the walker's left (every cycle is heading
normalised along +Z), so a position's coordinates (x, y, z) are its (left, up, forward) parts.
Errors are generated minus recorded: a negative forward offset means the model's joint is behind
the real one.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from walkfit._validation import check_instance
from walkfit.fitting._objective import GROUP_JOINTS, GROUPS, WalkObjective
from walkfit.mocap import retarget_to_loa1
from walkfit.mocap._reference import ReferenceWalk
from walkfit.walk._extensions import PAPER_MODEL, ModelSpec
from walkfit.walk._generator import generate_positions

#: The walker's axes in the order of a position's coordinates (x, y, z).
AXES: tuple = ("left", "up", "forward")
#: Metres to centimetres (every table here is in cm).
CM = 100.0


def _split(errors: np.ndarray) -> dict:
    """RMS, constant and varying parts (m) of errors (F, J, 3), and the constant per axis.

    The constant of a joint is its mean error vector over the frames; the group's constant is the
    RMS over its joints of their means' norms, the varying part the RMS of what is left, so
    ``rms**2 = constant**2 + varying**2`` (to rounding); per axis, the RMS over the joints of that
    coordinate of the means (their squares add up to the constant's).
    """
    mean = errors.mean(axis=0)                                   # (J, 3)
    rest = errors - mean
    out = {"rms": np.sqrt(np.mean(np.sum(errors * errors, axis=-1))),
           "constant": np.sqrt(np.mean(np.sum(mean * mean, axis=-1))),
           "varying": np.sqrt(np.mean(np.sum(rest * rest, axis=-1)))}
    for axis, column in zip(AXES, np.sqrt(np.mean(mean * mean, axis=0))):
        out[f"constant {axis}"] = column
    return out


@dataclass(frozen=True, eq=False)
class Diagnosis:
    """The errors of a walk against a reference at every frame of the cycle, root relative.

    Attributes
    ----------
    reference_name : str
    frames : ndarray of int, shape (F,)
        The cycle frames compared (every frame of the shorter of the two cycles).
    joints : tuple of str
        The objective's 9 joints (head top, elbows, wrists, ankles, toe bases), group by group.
    groups : tuple of str
        Each joint's group (:data:`walkfit.fitting.GROUPS`).
    errors : ndarray, shape (F, 9, 3)
        Generated minus recorded position of each joint relative to the root (m), coordinates
        (x, y, z) = (left, up, forward).
    """

    reference_name: str
    frames: np.ndarray
    joints: tuple
    groups: tuple
    errors: np.ndarray

    def _group_mask(self, group):
        return np.array([g == group for g in self.groups])

    def group_table(self) -> pd.DataFrame:
        """Per joint group and over all joints: RMS, constant and varying parts, in cm.

        Returns
        -------
        pandas.DataFrame
            Index: the groups and ``'all'``; columns ``rms``, ``constant``, ``varying``,
            ``constant left``, ``constant up``, ``constant forward`` (cm).
            ``rms**2 = constant**2 + varying**2`` and the three axis parts add up to the
            constant in squares.
        """
        rows = {g: _split(self.errors[:, self._group_mask(g)]) for g in GROUPS}
        rows["all"] = _split(self.errors)
        return CM * pd.DataFrame(rows).T

    def joint_table(self) -> pd.DataFrame:
        """Per joint: RMS, constant and varying parts, and the signed mean error per axis (cm).

        Returns
        -------
        pandas.DataFrame
            Index: the 9 joints; columns ``group``, ``rms``, ``constant``, ``varying``,
            ``mean left``, ``mean up``, ``mean forward`` (signed: generated minus recorded).
        """
        rows = []
        for j, (name, group) in enumerate(zip(self.joints, self.groups)):
            parts = _split(self.errors[:, j:j + 1])
            mean = self.errors[:, j].mean(axis=0)
            rows.append({"joint": name, "group": group,
                         **{k: CM * parts[k] for k in ("rms", "constant", "varying")},
                         **{f"mean {axis}": CM * m for axis, m in zip(AXES, mean)}})
        return pd.DataFrame(rows).set_index("joint")

    def frame_table(self) -> pd.DataFrame:
        """The RMS error per frame and joint group (cm): frames × groups, plus ``'all'``."""
        distance2 = np.sum(self.errors * self.errors, axis=-1)             # (F, 9)
        data = {g: np.sqrt(distance2[:, self._group_mask(g)].mean(axis=1)) for g in GROUPS}
        data["all"] = np.sqrt(distance2.mean(axis=1))
        return CM * pd.DataFrame(data, index=pd.Index(self.frames, name="frame"))

    def distances(self) -> pd.DataFrame:
        """The distance of every joint from its recorded position at every frame (cm): frames ×
        joints, the frame × joint error strip."""
        return CM * pd.DataFrame(np.linalg.norm(self.errors, axis=-1), columns=list(self.joints),
                                 index=pd.Index(self.frames, name="frame"))


def diagnose(reference: ReferenceWalk, vector, frames=None) -> Diagnosis:
    """The errors of the walk of ``vector`` against ``reference`` at every frame, root relative.

    Parameters
    ----------
    reference : ReferenceWalk
    vector : array_like, shape (14,) or (14 + E,)
        The paper's attribute vector, or a full extended vector
        (:meth:`walkfit.walk.ModelSpec.full_vector`).
    frames : sequence of int, optional
        Cycle frames to compare; default every frame of the shorter of the two cycles.

    Returns
    -------
    Diagnosis

    Examples
    --------
    >>> from walkfit.mocap import synthetic_reference
    >>> ref = synthetic_reference(seed=0)
    >>> d = diagnose(ref, ref.hidden_vector)
    >>> d.errors.shape, float(d.group_table().loc["all", "rms"])
    ((130, 9, 3), 0.0)
    """
    check_instance(reference, "reference", ReferenceWalk)
    n = min(reference.phase_frames.cycle_frames, reference.n_frames)
    frames = np.arange(n) if frames is None else np.asarray(frames, dtype=np.intp)
    joints = tuple(j for g in GROUPS for j in GROUP_JOINTS[g])
    groups = tuple(g for g in GROUPS for _ in GROUP_JOINTS[g])
    index = np.concatenate([[reference.skeleton.index("HumanoidRoot")], reference.skeleton.indices(joints)])
    generated, _ = generate_positions(vector, reference.phase_frames, reference.skeleton,
                                      frames=frames, joints=index)
    recorded = reference.positions[frames][:, index]
    errors = (generated[:, 1:] - generated[:, :1]) - (recorded[:, 1:] - recorded[:, :1])
    return Diagnosis(reference.name, frames, joints, groups, errors)


# ---------------------------------------------------------------------------------------------
# What would lower the objective most
# ---------------------------------------------------------------------------------------------

def _weighted_residuals(objective, full_vectors) -> np.ndarray:
    """The objective's weighted residuals (B, R) of full vectors: ``sum r**2`` is eq. (1) (x too)."""
    positions, _ = generate_positions(full_vectors, objective.phase_frames, objective.skeleton,
                                      frames=objective.frames, joints=objective._joints)
    relative = positions[:, :, 1:] - positions[:, :, :1] - objective._target
    return (relative * np.sqrt(objective._w_coords)).reshape(len(full_vectors), -1)


def _projected(residual, columns) -> float:
    """``|P r|^2``: the squared length of the residual's projection on the columns' span."""
    if columns.shape[1] == 0:
        return 0.0
    coefficients, *_ = np.linalg.lstsq(columns, residual, rcond=None)
    fitted = columns @ coefficients
    return float(fitted @ fitted)


def first_order_drops(reference: ReferenceWalk, vector, model=None, candidates=None,
                      relative_step: float = 0.01) -> pd.Series:
    """The objective drop a Gauss-Newton step predicts for freeing each candidate extension.

    Linearises the weighted residuals ``r`` of eq. (1)-(2) at ``vector`` (a Jacobian by central
    differences, each component moved by ``relative_step`` of its neighbour step). With ``P`` the
    columns of the model's own attributes and ``E`` a candidate's, the predicted drop is
    ``|proj_[P, E] r|^2 - |proj_P r|^2``: what the candidate's components lower the linearised
    objective by, beyond what the model's own attributes can (0 for a fitted model, which its own
    attributes cannot improve to first order). Linear: reach limits and curvature are ignored,
    so it ranks; :func:`refit_drops` measures.

    Parameters
    ----------
    reference : ReferenceWalk
    vector : array_like, shape (model.dim,)
        The model's search vector (for the paper's model, the 14 attributes).
    model : ModelSpec, optional
        The model ``vector`` belongs to (default the paper's).
    candidates : sequence of str, optional
        Extensions to rank (default every one the model does not have).
    relative_step : float
        The finite-difference step, a share of each component's neighbour step.

    Returns
    -------
    pandas.Series
        Predicted drop (m², weighted as eq. 2) per candidate, largest first.
    """
    from walkfit.walk._extensions import (
        COMPONENT_NAMES,
        EXTENDED_NAMES,
        EXTENSION_BY_NAME,
        PAPER_MODEL,
        ModelSpec,
    )

    model = PAPER_MODEL if model is None else check_instance(model, "model", ModelSpec)
    if candidates is None:
        candidates = [e for e in EXTENSION_BY_NAME if e not in model.extensions]
    objective = WalkObjective(reference, model=model)
    full = ModelSpec("all").full_vector(ModelSpec("all").search_vector(model.full_vector(vector)))
    steps = ModelSpec("all").steps * relative_step
    probes = np.repeat(full[None], 2 * len(full) + 1, axis=0)
    for k, step in enumerate(steps):
        probes[1 + 2 * k, k] -= step
        probes[2 + 2 * k, k] += step
    residuals = _weighted_residuals(objective, probes)
    r = -residuals[0]
    jacobian = ((residuals[2::2] - residuals[1::2]) / (2 * steps[:, None])).T       # (R, 28)
    own = [EXTENDED_NAMES.index(n) for n in model.names]
    base = _projected(r, jacobian[:, own])
    drops = {}
    for name in candidates:
        extra = [len(EXTENDED_NAMES) - len(COMPONENT_NAMES) + COMPONENT_NAMES.index(c)
                 for c in EXTENSION_BY_NAME[name].component_names]
        drops[name] = _projected(r, jacobian[:, own + extra]) - base
    return pd.Series(drops, name="first-order drop (m²)").sort_values(ascending=False)


#: The evaluation budget of :func:`refit` (restarts included): a fraction of a second to a second.
REFIT_EVALUATIONS: int = 3000


def refit(reference: ReferenceWalk, vector, model=None, target=None, *,
          max_nfev: int = REFIT_EVALUATIONS, seed=0, callback=None):
    """Fit a model from another model's fitted vector, by least squares (a second at most).

    The start is ``vector`` (a search vector of ``model``) with every component ``target`` adds
    neutral; the fit is :func:`walkfit.fitting.fit_least_squares` of the target's objective
    (restarts included) within ``max_nfev`` evaluations, and never ends above its start. Reruns
    with the same seed are identical. The app's "What the model misses" page refits with it;
    ``scripts/ablation.py`` searches harder.

    Parameters
    ----------
    reference : ReferenceWalk
    vector : array_like, shape (model.dim,)
    model : ModelSpec, optional
        The model ``vector`` belongs to (default the paper's).
    target : ModelSpec or str, optional
        The model to fit (default ``model``); a str names an extension to add to ``model``.
    max_nfev : int
        The fit's budget of evaluations.
    seed : None, int or Generator
        Randomness of the fit's restarts.
    callback : callable, optional
        Passed on to :func:`walkfit.fitting.fit_least_squares` (returning True stops the fit).

    Returns
    -------
    (ModelSpec, ndarray, float)
        The fitted model, its best search vector and objective.

    Examples
    --------
    >>> from walkfit.mocap import synthetic_reference
    >>> ref = synthetic_reference(seed=0)
    >>> model, x, fun = refit(ref, ref.hidden_vector, target="arm_lag")
    >>> model.extensions, x.shape, fun
    (('arm_lag',), (15,), 0.0)
    """
    from walkfit.fitting import fit_least_squares

    model = PAPER_MODEL if model is None else check_instance(model, "model", ModelSpec)
    if target is None:
        target = model
    elif isinstance(target, str):
        target = ModelSpec(model.extensions + (target,))
    target = check_instance(target, "target", ModelSpec)
    objective = WalkObjective(reference, model=target)
    x = target.search_vector(model.full_vector(vector))
    fun = float(objective(x))
    fit = fit_least_squares(objective, x, max_nfev=max_nfev, seed=seed, callback=callback)
    if fit.fun < fun:
        x, fun = fit.x, float(fit.fun)
    return target, x, fun


def rank_extensions(reference: ReferenceWalk, vector, model=None, candidates=None,
                    refit_each: bool = False) -> pd.DataFrame:
    """What in the model would lower the objective most, ranked.

    Parameters
    ----------
    reference : ReferenceWalk
    vector : array_like, shape (model.dim,)
        A fitted vector of ``model``.
    model : ModelSpec, optional
        Default the paper's.
    candidates : sequence of str, optional
        Extensions to rank (default every one the model does not have).
    refit_each : bool
        Also fit the model plus each candidate (:func:`refit`) and measure the drop.

    Returns
    -------
    pandas.DataFrame
        Index: the candidates, largest predicted drop first; columns ``first-order drop (m²)``
        (:func:`first_order_drops`), its share of the objective, and with ``refit_each`` the
        ``fitted drop (m²)`` and its share.
    """

    model = PAPER_MODEL if model is None else model
    current = float(WalkObjective(reference, model=model)(np.asarray(vector, dtype=float)))
    table = first_order_drops(reference, vector, model, candidates).to_frame()
    table["first-order share"] = table.iloc[:, 0] / current
    if refit_each:
        fitted = [current - refit(reference, vector, model, name)[2] for name in table.index]
        table["fitted drop (m²)"] = fitted
        table["fitted share"] = table["fitted drop (m²)"] / current
    return table


# ---------------------------------------------------------------------------------------------
# What the fit compares against
# ---------------------------------------------------------------------------------------------

def target_gap(reference: ReferenceWalk) -> pd.Series:
    """How far the LOA1 skeleton posed by inverse kinematics lies from what the fit compares with.

    The objective compares against ``reference.positions``: the recorded joints' positions copied
    onto the LOA1 joint names (:func:`walkfit.mocap.loa1_positions`). The paper's Fig. 6-7
    pipeline fits against the LOA1 skeleton posed to follow the recording
    (:func:`walkfit.mocap.retarget_to_loa1` of ``reference.motion``). This gives the largest
    distance between the two over the cycle, per joint group of the objective (``scripts/fit_targets.py``
    compares the fits against both).

    Returns
    -------
    pandas.Series
        Largest distance (mm) per group of :data:`walkfit.fitting.GROUPS` and over all
        21 joints (``'any joint'``); empty for a reference without a recorded motion.
    """

    check_instance(reference, "reference", ReferenceWalk)
    if reference.motion is None:
        return pd.Series(dtype=float, name="largest IK distance (mm)")
    posed = retarget_to_loa1(reference.motion).positions
    distance = 1000.0 * np.linalg.norm(posed - reference.positions, axis=-1)     # (F, 21) mm
    gaps = {g: float(distance[:, reference.skeleton.indices(GROUP_JOINTS[g])].max()) for g in GROUPS}
    gaps["any joint"] = float(distance.max())
    return pd.Series(gaps, name="largest IK distance (mm)")
