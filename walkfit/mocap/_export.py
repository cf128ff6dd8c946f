"""BVH export of any motion: a mocap :class:`~walkfit.mocap.Motion`, a procedural LOA1
:class:`~walkfit.walk.WalkCycle`, or plain arrays.

The file is in metres, +Y up, with ``Xposition Yposition Zposition Zrotation Xrotation
Yrotation`` on the root and ``Zrotation Xrotation Yrotation`` on every other joint (the order
most tools write). A leaf joint named ``<parent>_End`` (as the reader names End Sites) is written
as an End Site; any other leaf is written as a joint with a zero-length End Site, so its name
survives. No reference pose is added: frame k of the file is frame k of the motion.
"""
from __future__ import annotations

import warnings

import numpy as np
from scipy.spatial.transform import Rotation

from walkfit._validation import check_array, check_positive
from walkfit.errors import InputError, InputTypeError
from walkfit.mocap._destinations import write_atomic
from walkfit.walk._skeleton import Skeleton

_ORDER = "ZXY"
_ROT_CHANNELS = "Zrotation Xrotation Yrotation"


def _fmt(values) -> str:
    return " ".join(f"{v + 0.0:.10g}" for v in values)  # + 0.0: no "-0"


def bvh_text(skeleton: Skeleton, local_rotations, root_positions, frame_rate: float,
             translations=None) -> str:
    """The BVH text of a motion given as arrays.

    Parameters
    ----------
    skeleton : Skeleton
        J joints, offsets in metres.
    local_rotations : array_like, shape (F, J, 3, 3)
    root_positions : array_like, shape (F, 3)
    frame_rate : float
        Frames per second (> 0).
    translations : array_like of shape (F, J, 3) or None
        Per-frame local offsets (then every joint gets position channels).

    Returns
    -------
    str

    Raises
    ------
    InputError
        For shapes that do not match the skeleton, non-finite values or a bad frame rate.
    InputTypeError
        For arrays that are not numbers.

    Examples
    --------
    >>> import numpy as np
    >>> sk = Skeleton(("root", "root_End"), [-1, 0], [[0, 0, 0], [0, 1.0, 0]])
    >>> text = bvh_text(sk, np.tile(np.eye(3), (1, 2, 1, 1)), np.zeros((1, 3)), 100.0)
    >>> print(text.splitlines()[1], text.splitlines()[-2:])
    ROOT root ['Frame Time: 0.01', '0 0 0 0 0 0']
    """
    n_joints = skeleton.n_joints
    rot = check_array(local_rotations, "local_rotations", shape=("F", n_joints, 3, 3), finite=False)
    root = check_array(root_positions, "root_positions", shape=(rot.shape[0], 3), finite=False)
    if rot.shape[0] < 1:
        raise InputError("the motion has no frames")
    frame_rate = check_positive(frame_rate, "frame_rate")
    if not (np.all(np.isfinite(rot)) and np.all(np.isfinite(root))):
        raise InputError("the motion holds NaN or inf")
    tr = None
    if translations is not None:
        tr = check_array(translations, "translations", shape=(rot.shape[0], n_joints, 3))
    parents = skeleton.parents
    children = [[] for _ in range(n_joints)]
    for j in range(1, n_joints):
        children[parents[j]].append(j)
    names = skeleton.names
    end_site = [not children[j] and j > 0 and tr is None and names[j] == f"{names[parents[j]]}_End"
                for j in range(n_joints)]
    lines = ["HIERARCHY"]
    order = []  # joints with channels, in file order

    stack = [("open", 0, 0)]  # iterative depth-first walk: no recursion limit on deep skeletons
    while stack:
        action, j, depth = stack.pop()
        pad = "\t" * depth
        if action == "close":
            if not children[j]:
                lines.extend([f"{pad}\tEnd Site", f"{pad}\t{{", f"{pad}\t\tOFFSET 0 0 0", f"{pad}\t}}"])
            lines.append(f"{pad}}}")
            continue
        if end_site[j]:
            lines.extend([f"{pad}End Site", f"{pad}{{", f"{pad}\tOFFSET {_fmt(skeleton.offsets[j])}",
                          f"{pad}}}"])
            continue
        keyword = "ROOT" if j == 0 else "JOINT"
        offset = np.zeros(3) if j == 0 else skeleton.offsets[j]
        lines.extend([f"{pad}{keyword} {names[j]}", f"{pad}{{", f"{pad}\tOFFSET {_fmt(offset)}"])
        if j == 0 or tr is not None:
            lines.append(f"{pad}\tCHANNELS 6 Xposition Yposition Zposition {_ROT_CHANNELS}")
        else:
            lines.append(f"{pad}\tCHANNELS 3 {_ROT_CHANNELS}")
        order.append(j)
        stack.append(("close", j, depth))
        stack.extend(("open", c, depth + 1) for c in reversed(children[j]))
    n_frames = rot.shape[0]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # gimbal lock: angles still reproduce R
        euler = Rotation.from_matrix(rot[:, order].reshape(-1, 3, 3)).as_euler(
            _ORDER, degrees=True).reshape(n_frames, len(order), 3)
    columns = []
    for k, j in enumerate(order):
        if j == 0:
            columns.append(root)
        elif tr is not None:
            columns.append(tr[:, j])
        columns.append(euler[:, k])
    data = np.concatenate(columns, axis=1)
    lines.extend(["MOTION", f"Frames: {n_frames}", f"Frame Time: {1.0 / frame_rate:.10g}"])
    lines.extend(_fmt(row) for row in data)
    return "\n".join(lines) + "\n"


def write_bvh(motion, path=None, *, skeleton=None, local_rotations=None, root_positions=None,
              frame_rate=None):
    """Write a motion as a BVH file.

    Parameters
    ----------
    motion : Motion, WalkCycle or None
        Anything with ``skeleton``, ``local_rotations``, ``root_positions`` and ``frame_rate``
        (a mocap :class:`~walkfit.mocap.Motion`, a procedural
        :class:`~walkfit.walk.WalkCycle`); ``None`` to give the arrays by keyword.
    path : str, os.PathLike or None
        Where to write; ``None`` returns the text instead.
    skeleton, local_rotations, root_positions, frame_rate
        The motion as arrays when ``motion`` is None (see :func:`bvh_text`).

    Returns
    -------
    pathlib.Path or str
        The path written, or the text when ``path`` is None.

    Raises
    ------
    InputTypeError
        When ``motion`` lacks the needed attributes.
    InputError
        For inconsistent arrays.
    OutputError
        When ``path`` cannot be written (:func:`walkfit.mocap._destinations.write_atomic`: nothing is
        left behind).
    """
    translations = None
    if motion is not None:
        missing = [a for a in ("skeleton", "local_rotations", "root_positions", "frame_rate")
                   if not hasattr(motion, a)]
        if missing:
            raise InputTypeError(
                f"write_bvh: {type(motion).__name__} has no {', '.join(missing)}; pass a Motion "
                "or WalkCycle, or the arrays by keyword (a ReferenceWalk's .motion is a Motion)")
        skeleton, local_rotations = motion.skeleton, motion.local_rotations
        root_positions, frame_rate = motion.root_positions, motion.frame_rate
        translations = getattr(motion, "translations", None)
    elif skeleton is None or local_rotations is None or root_positions is None or frame_rate is None:
        raise InputTypeError("write_bvh: give a motion, or skeleton, local_rotations, root_positions "
                        "and frame_rate")
    text = bvh_text(skeleton, local_rotations, root_positions, frame_rate, translations)
    if path is None:
        return text
    return write_atomic(path, text, "path")
