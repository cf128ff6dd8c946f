"""Acclaim ASF (skeleton) and AMC (motion) readers, as used by the CMU database.

Acclaim convention: each bone has a rest ``direction`` (unit vector, world frame of the rest
pose) and ``length``, and an ``axis`` (three angles and their order) giving the bone's local
frame ``C``. An AMC line gives the bone's dof values; their rotation ``M`` applies the listed dofs
in order (``rx ry rz`` gives ``M = Rz @ Ry @ Rx``). In world-aligned frames the bone's rotation
relative to its parent is ``L = C @ M @ C^-1``, and its end is its start plus ``G @ (direction *
length)``, ``G`` being the product of ``L`` along the chain from the root.

The generic :class:`~walkfit.mocap.motion.Motion` has one joint per bone, placed at the bone's
START (so joint ``lfemur`` is the hip, ``ltibia`` the knee, like the cgspeed BVH names
``LeftUpLeg``, ``LeftLeg``), whose offset is its parent bone's vector; leaf bones get an end-site
joint ``<bone>_end``. Joint 0 is ``root``. Lengths are converted with ``metres = value / length
* 0.0254`` (Acclaim lengths divided by ``:units length`` are inches; CMU: x 0.0254/0.45).

Errors in either file raise :class:`walkfit.errors.MocapFormatError` naming file and line.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from walkfit.errors import MocapFormatError
from walkfit.mocap.motion import Motion, read_text_source
from walkfit.mocap.tokens import finite_number
from walkfit.skeleton import Skeleton

#: CMU's capture rate; AMC files store none.
CMU_FRAME_RATE = 120.0
_ROT_DOFS = ("rx", "ry", "rz")
_ALL_DOFS = ("rx", "ry", "rz", "tx", "ty", "tz", "l")


@dataclass(frozen=True, eq=False)
class AsfSkeleton:
    """An Acclaim skeleton as read from an ASF file.

    Attributes
    ----------
    name : str
        The ``:name`` entry.
    bones : tuple of str
        Bone names, B of them, parents before children (``:hierarchy`` order).
    parents : ndarray, shape (B,)
        Index of each bone's parent bone, -1 for bones attached to the root.
    vectors : ndarray, shape (B, 3)
        ``direction * length`` in metres, rest-pose world frame.
    axes : ndarray, shape (B, 3, 3)
        Each bone's local frame ``C``.
    dofs : tuple of tuple of str
        Each bone's dof names in AMC order (lower case, e.g. ``('rx', 'ry', 'rz')``).
    root_order : tuple of str
        The root's AMC channel order (lower case, e.g. ``('tx', 'ty', 'tz', 'rx', 'ry', 'rz')``).
    root_axis : ndarray, shape (3, 3)
        The root's frame from ``orientation`` and ``axis``.
    root_position : ndarray, shape (3,)
        ``position`` in metres.
    degrees : bool
        Whether angles are in degrees (``:units angle deg``).
    scale : float
        Metres per ASF length unit.
    source : str
        Path or upload name.
    """

    name: str
    bones: tuple
    parents: np.ndarray
    vectors: np.ndarray
    axes: np.ndarray
    dofs: tuple
    root_order: tuple
    root_axis: np.ndarray
    root_position: np.ndarray
    degrees: bool
    scale: float
    source: str

    def skeleton(self) -> Skeleton:
        """The generic skeleton: ``root``, one joint per bone at the bone's start, leaf end sites.

        Returns
        -------
        Skeleton
            J = 1 + B + (number of leaf bones) joints.
        """
        names = ["root"]
        parents = [-1]
        offsets = [np.zeros(3)]
        for b, bone in enumerate(self.bones):
            p = self.parents[b]
            names.append(bone)
            parents.append(0 if p < 0 else p + 1)
            offsets.append(np.zeros(3) if p < 0 else self.vectors[p])
        has_child = np.zeros(len(self.bones), dtype=bool)
        has_child[self.parents[self.parents >= 0]] = True
        for b in np.flatnonzero(~has_child):
            names.append(f"{self.bones[b]}_end")
            parents.append(b + 1)
            offsets.append(self.vectors[b])
        return Skeleton(tuple(names), np.asarray(parents, dtype=int), np.asarray(offsets, dtype=float))


def _axis_matrix(angles, order, degrees):
    """Rotation applying the axis angles in ``order`` (e.g. 'XYZ': x first): (3,3)."""
    seq = order.lower()
    vals = [angles["xyz".index(c)] for c in seq]
    return Rotation.from_euler(seq, vals, degrees=degrees).as_matrix()


def read_asf(source, name=None, scale="auto") -> AsfSkeleton:
    """Read an Acclaim ASF skeleton.

    Parameters
    ----------
    source : str, os.PathLike or bytes
        A path, or the file's content (``bytes``, or ``str`` holding a newline).
    name : str or None
        Display name for content given as text.
    scale : float or 'auto'
        Metres per length unit; ``'auto'`` reads ``:units length`` as the number of file units
        per inch (CMU: 0.45, giving 0.0254 / 0.45).

    Returns
    -------
    AsfSkeleton

    Raises
    ------
    MocapFormatError
        For a defect of the file (with its line).

    Examples
    --------
    >>> asf = read_asf('''
    ... :units
    ...   length 1
    ...   angle deg
    ... :root
    ...   order TX TY TZ RX RY RZ
    ...   axis XYZ
    ...   position 0 0 0
    ...   orientation 0 0 0
    ... :bonedata
    ...   begin
    ...     name shin
    ...     direction 0 -1 0
    ...     length 10
    ...     axis 0 0 0 XYZ
    ...     dof rx
    ...   end
    ... :hierarchy
    ...   begin
    ...     root shin
    ...   end
    ... ''')
    >>> asf.bones, asf.dofs, round(float(asf.vectors[0, 1]), 3)
    (('shin',), (('rx',),), -0.254)
    """
    text, where = read_text_source(source, name)
    lines = text.splitlines()
    length_unit, degrees = 1.0, True
    asf_name = ""
    root = {}
    bones = {}  # name -> dict
    bone_order = []
    hierarchy = []  # (parent, child, line)
    section = None
    current = None
    in_hier = False
    seen = set()
    i = 0
    n = len(lines)
    while i < n:
        raw = lines[i]
        lineno = i + 1
        i += 1
        stripped = raw.split("#", 1)[0].strip()
        if not stripped:
            continue
        parts = stripped.split()
        key = parts[0].lower()
        if key.startswith(":"):
            if current is not None:
                raise MocapFormatError(where, lineno, f"bone {current.get('name')!r} has no 'end'")
            section = key
            seen.add(section)
            if section == ":name":
                asf_name = " ".join(parts[1:])
            elif section == ":units" and len(parts) > 1:
                raise MocapFormatError(where, lineno, "':units' takes its entries on the lines below")
            continue
        if section == ":units":
            if key == "length":
                length_unit = _float_token(parts, 1, where, lineno, "units length")
                if length_unit <= 0:
                    raise MocapFormatError(where, lineno, f"units length must be positive, got {parts[1]!r}")
            elif key == "angle":
                if len(parts) < 2 or parts[1].lower() not in ("deg", "rad"):
                    raise MocapFormatError(where, lineno, "units angle must be 'deg' or 'rad'")
                degrees = parts[1].lower() == "deg"
        elif section == ":root":
            if key in ("order",):
                order = tuple(p.lower() for p in parts[1:])
                bad = [p for p in order if p not in _ALL_DOFS[:6]]
                if bad or len(set(order)) != len(order) or not order:
                    raise MocapFormatError(
                        where, lineno, f"root order must list distinct TX TY TZ RX RY RZ, got {parts[1:]}")
                root["order"] = order
            elif key == "axis":
                if len(parts) != 2 or sorted(parts[1].upper()) != ["X", "Y", "Z"]:
                    raise MocapFormatError(where, lineno, f"root axis must be an order like XYZ, got {parts[1:]}")
                root["axis"] = parts[1].upper()
            elif key in ("position", "orientation"):
                root[key] = _floats(parts[1:], 3, where, lineno, f"root {key}")
        elif section == ":bonedata":
            if key == "begin":
                if current is not None:
                    raise MocapFormatError(where, lineno, "'begin' inside a bone (missing 'end')")
                current = {"line": lineno, "dof": ()}
            elif key == "end":
                if current is None:
                    raise MocapFormatError(where, lineno, "'end' without 'begin'")
                for field in ("name", "direction", "length", "axis"):
                    if field not in current:
                        raise MocapFormatError(where, lineno, f"bone ending here has no {field!r}")
                if current["name"] in bones:
                    raise MocapFormatError(where, lineno, f"bone {current['name']!r} defined twice")
                bones[current["name"]] = current
                bone_order.append(current["name"])
                current = None
            elif current is None:
                raise MocapFormatError(where, lineno, f"{parts[0]!r} outside a bone's begin/end")
            elif key == "name":
                if len(parts) != 2:
                    raise MocapFormatError(where, lineno, "bone name must be one word")
                if parts[1].lower() == "root":
                    raise MocapFormatError(where, lineno, "a bone cannot be named 'root'")
                current["name"] = parts[1]
            elif key == "direction":
                current["direction"] = _floats(parts[1:], 3, where, lineno, "direction")
            elif key == "length":
                current["length"] = _float_token(parts, 1, where, lineno, "length")
                if len(parts) != 2 or current["length"] < 0:
                    raise MocapFormatError(where, lineno, f"length must be one number >= 0, got {parts[1:]}")
            elif key == "axis":
                if len(parts) != 5 or sorted(parts[4].upper()) != ["X", "Y", "Z"]:
                    raise MocapFormatError(where, lineno, f"axis must be three angles and an order like XYZ, got {parts[1:]}")
                current["axis"] = (_floats(parts[1:4], 3, where, lineno, "axis"), parts[4].upper())
            elif key == "dof":
                dof = tuple(p.lower() for p in parts[1:])
                bad = [p for p in dof if p not in _ALL_DOFS]
                if bad or len(set(dof)) != len(dof):
                    raise MocapFormatError(where, lineno, f"dof must list distinct rx ry rz tx ty tz l, got {parts[1:]}")
                if any(d not in _ROT_DOFS for d in dof):
                    raise MocapFormatError(
                        where, lineno, f"bone {current.get('name')!r}: translation/length dofs "
                        f"({' '.join(d for d in dof if d not in _ROT_DOFS)}) are not supported")
                current["dof"] = dof
            # id, limits, bodymass, cofmass and continuation lines of limits are ignored
        elif section == ":hierarchy":
            if key == "begin":
                in_hier = True
            elif key == "end":
                in_hier = False
            elif in_hier:
                hierarchy.append((parts[0], parts[1:], lineno))
            else:
                raise MocapFormatError(where, lineno, f"{parts[0]!r} outside the hierarchy's begin/end")
    if current is not None:
        raise MocapFormatError(where, n, f"file ends inside bone {current.get('name')!r} (no 'end')")
    for needed in (":root", ":bonedata", ":hierarchy"):
        if needed not in seen:
            raise MocapFormatError(where, n, f"no {needed} section: not an ASF file?")
    if "order" not in root:
        raise MocapFormatError(where, n, "the :root section has no 'order'")
    # hierarchy -> parent order
    parent_of = {}
    for parent, children, lineno in hierarchy:
        if parent.lower() != "root" and parent not in bones:
            raise MocapFormatError(where, lineno, f"unknown bone {parent!r} in the hierarchy")
        for child in children:
            if child not in bones:
                raise MocapFormatError(where, lineno, f"unknown bone {child!r} in the hierarchy")
            if child in parent_of:
                raise MocapFormatError(where, lineno, f"bone {child!r} has two parents")
            parent_of[child] = "root" if parent.lower() == "root" else parent
    ordered = []
    index = {}
    frontier = ["root"]
    while frontier:
        nxt = []
        for p in frontier:
            for b in bone_order:
                if parent_of.get(b) == p and b not in index:
                    index[b] = len(ordered)
                    ordered.append(b)
                    nxt.append(b)
        frontier = nxt
    missing = [b for b in bone_order if b not in index]
    if missing:
        raise MocapFormatError(
            where, bones[missing[0]]["line"],
            f"bone {missing[0]!r} is not connected to the root in :hierarchy")
    if isinstance(scale, str) and scale == "auto":
        metres = 0.0254 / length_unit
    else:
        metres = float(scale)
        if not (np.isfinite(metres) and metres > 0):
            raise ValueError(f"scale must be a positive number or 'auto', got {scale!r}")
    parents = np.array([-1 if parent_of[b] == "root" else index[parent_of[b]] for b in ordered], dtype=int)
    vectors = np.zeros((len(ordered), 3))
    axes = np.zeros((len(ordered), 3, 3))
    for k, b in enumerate(ordered):
        d = np.asarray(bones[b]["direction"])
        norm = np.linalg.norm(d)
        if bones[b]["length"] > 0 and norm == 0:
            raise MocapFormatError(where, bones[b]["line"], f"bone {b!r} has a zero direction")
        vectors[k] = (d / norm if norm > 0 else d) * bones[b]["length"] * metres
        angles, order = bones[b]["axis"]
        axes[k] = _axis_matrix(angles, order, degrees)
    root_axis = _axis_matrix(root.get("orientation", [0, 0, 0]), root.get("axis", "XYZ"), degrees)
    return AsfSkeleton(
        name=asf_name, bones=tuple(ordered), parents=parents, vectors=vectors, axes=axes,
        dofs=tuple(bones[b]["dof"] for b in ordered), root_order=root["order"],
        root_axis=root_axis, root_position=np.asarray(root.get("position", [0, 0, 0])) * metres,
        degrees=degrees, scale=metres, source=where,
    )


def _float_token(parts, k, where, lineno, what):
    if len(parts) <= k:
        raise MocapFormatError(where, lineno, f"{what}: missing value")
    return _floats([parts[k]], 1, where, lineno, what)[0]


def _floats(tokens, count, where, lineno, what):
    if len(tokens) != count:
        raise MocapFormatError(where, lineno, f"{what} needs {count} numbers, got {len(tokens)}")
    return [finite_number(t, where, lineno, what) for t in tokens]


def read_amc(source, asf, name=None, frame_rate=CMU_FRAME_RATE) -> Motion:
    """Read an Acclaim AMC motion against its ASF skeleton into a :class:`Motion`.

    Parameters
    ----------
    source : str, os.PathLike or bytes
        A path, or the file's content (``bytes``, or ``str`` holding a newline).
    asf : AsfSkeleton or str or os.PathLike or bytes
        The skeleton, or an ASF file (path or content) to read with :func:`read_asf`.
    name : str or None
        Display name for content given as text.
    frame_rate : float
        Frames per second (AMC stores none; CMU captured at 120).

    Returns
    -------
    Motion
        Joints as in :meth:`AsfSkeleton.skeleton`; ``local_rotations[:, j] = C M C^-1``.

    Raises
    ------
    MocapFormatError
        Unknown or missing bones, wrong value counts, non-numeric or non-finite values, frame
        numbers out of sequence, no frames; with file and line.
    ValueError
        For a bad ``frame_rate``.
    """
    if not (np.isfinite(frame_rate) and frame_rate > 0):
        raise ValueError(f"frame_rate must be a positive number, got {frame_rate!r}")
    if not isinstance(asf, AsfSkeleton):
        asf = read_asf(asf)
    text, where = read_text_source(source, name)
    lines = text.splitlines()
    # column layout: root channels, then each bone's dofs
    layout = {"root": (0, len(asf.root_order))}
    col = len(asf.root_order)
    for b, bone in enumerate(asf.bones):
        if asf.dofs[b]:
            layout[bone] = (col, len(asf.dofs[b]))
            col += len(asf.dofs[b])
    n_cols = col
    degrees = asf.degrees
    rows = []
    current = None
    filled = set()
    frame_no = None
    frame_line = None

    def close_frame(lineno):
        if current is None:
            return
        missing = [b for b in layout if b not in filled]
        if missing:
            raise MocapFormatError(
                where, lineno, f"frame {frame_no} (line {frame_line}) has no line for bone(s) "
                f"{', '.join(missing[:5])}{' ...' if len(missing) > 5 else ''}")
        rows.append(current)

    for k, raw in enumerate(lines):
        lineno = k + 1
        s = raw.strip()
        if not s or s.startswith("#"):
            continue
        if s.startswith(":"):
            if rows or current is not None:
                raise MocapFormatError(where, lineno, f"header line {s[:30]!r} after the first frame")
            if s.upper().startswith(":RADIANS"):
                degrees = False
            elif s.upper().startswith(":DEGREES"):
                degrees = True
            continue
        parts = s.split()
        if len(parts) == 1 and parts[0].isdigit():
            close_frame(lineno)
            number = int(parts[0])
            if frame_no is not None and number != frame_no + 1:
                raise MocapFormatError(
                    where, lineno, f"frame number {number} does not follow frame {frame_no}")
            frame_no, frame_line = number, lineno
            current = np.full(n_cols, np.nan)
            filled = set()
            continue
        if current is None:
            raise MocapFormatError(where, lineno, f"expected a frame number, got {s[:30]!r}")
        bone = parts[0]
        if bone not in layout:
            known = bone in asf.bones
            raise MocapFormatError(
                where, lineno, f"bone {bone!r} " + ("has no dofs in the ASF" if known else
                                                   f"is not in the skeleton {asf.source}"))
        if bone in filled:
            raise MocapFormatError(where, lineno, f"bone {bone!r} appears twice in frame {frame_no}")
        start, count = layout[bone]
        values = parts[1:]
        if len(values) != count:
            raise MocapFormatError(
                where, lineno, f"bone {bone!r} needs {count} values, got {len(values)}")
        current[start:start + count] = _floats(values, count, where, lineno, f"bone {bone!r}")
        filled.add(bone)
    close_frame(len(lines))
    if not rows:
        raise MocapFormatError(where, len(lines), "no frames in the AMC file")
    data = np.vstack(rows)
    return _amc_motion(asf, layout, data, degrees, frame_rate, where)


def _dof_rotation(values, dofs, degrees):
    """Rotation applying the listed rotation dofs in order: (F, n) -> (F, 3, 3)."""
    return Rotation.from_euler("".join(d[1] for d in dofs), values, degrees=degrees).as_matrix()


def _amc_motion(asf, layout, data, degrees, frame_rate, where):
    skeleton = asf.skeleton()
    n_frames = data.shape[0]
    rotations = np.tile(np.eye(3), (n_frames, skeleton.n_joints, 1, 1))
    root_pos = np.tile(asf.root_position, (n_frames, 1))
    start, count = layout["root"]
    rot_cols, rot_dofs = [], []
    for k, ch in enumerate(asf.root_order):
        if ch.startswith("t"):
            root_pos[:, "xyz".index(ch[1])] = data[:, start + k] * asf.scale
        else:
            rot_cols.append(start + k)
            rot_dofs.append(ch)
    c = asf.root_axis
    if rot_dofs:
        m = _dof_rotation(data[:, rot_cols], rot_dofs, degrees)
        rotations[:, 0] = c @ m @ c.T
    else:
        rotations[:, 0] = np.eye(3)
    for b, bone in enumerate(asf.bones):
        if bone not in layout:
            continue
        start, count = layout[bone]
        m = _dof_rotation(data[:, start:start + count], asf.dofs[b], degrees)
        c = asf.axes[b]
        rotations[:, b + 1] = c @ m @ c.T
    src = f"file:{where}" if not where.startswith("<") else where
    return Motion(skeleton, root_pos, rotations, frame_rate, src)
