"""Acclaim ASF (skeleton) and AMC (motion) files, as used by the CMU database: read and write.

Acclaim convention: each bone has a rest ``direction`` (unit vector, world frame of the rest
pose) and ``length``, and an ``axis`` (three angles and their order) giving the bone's local
frame ``C``. An AMC line gives the bone's dof values; their rotation ``M`` applies the listed dofs
in order (``rx ry rz`` gives ``M = Rz @ Ry @ Rx``). In world-aligned frames the bone's rotation
relative to its parent is ``L = C @ M @ C^-1``, and its end is its start plus ``G @ (direction *
length)``, ``G`` being the product of ``L`` along the chain from the root.

The generic :class:`~walkfit.mocap.Motion` has one joint per bone, placed at the bone's
START (so joint ``lfemur`` is the hip, ``ltibia`` the knee, like the cgspeed BVH names
``LeftUpLeg``, ``LeftLeg``), whose offset is its parent bone's vector; leaf bones get an end-site
joint ``<bone>_end``. Joint 0 is ``root``. Lengths are converted with ``metres = value / length
* 0.0254`` (Acclaim lengths divided by ``:units length`` are inches; CMU: x 0.0254/0.45).

Errors in either file raise :class:`walkfit.errors.MocapFormatError` naming file and line.
:func:`read_asf` reads a skeleton, :func:`load_asf_amc` a skeleton and its motion;
:func:`save_asf_amc` writes a motion (a cgspeed BVH of a CMU trial with CMU's bone names) as an
ASF and an AMC that :func:`load_asf_amc` reads back as the same motion.
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass, field

import numpy as np
from scipy.spatial.transform import Rotation

from walkfit._validation import check_instance, check_option, check_positive, check_scalar
from walkfit.errors import InputError, MocapFormatError
from walkfit.mocap._destinations import check_destination, write_atomic
from walkfit.mocap._motion import Motion, first_lines, read_text_source
from walkfit.mocap._tokens import finite_number, is_count, scale_option
from walkfit.walk._skeleton import Skeleton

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

    The steps: read the sections line by line (:func:`_read_asf_sections`), check that the file
    is complete, put the bones in ``:hierarchy`` order (:func:`_order_bones`), and turn directions,
    lengths and axes into vectors in metres and rotation matrices (:func:`_bone_geometry`).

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
    InputError
        For a bad ``scale``.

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
    fixed_scale = scale_option(scale)
    text, where = read_text_source(source, name, sniff=sniff_asf)
    lines = text.splitlines()
    asf = _read_asf_sections(lines, where)
    _check_asf_complete(asf, len(lines))
    ordered, parent_of = _order_bones(asf)
    metres = 0.0254 / asf.length_unit if fixed_scale is None else fixed_scale
    index = {b: k for k, b in enumerate(ordered)}
    parents = np.array([-1 if parent_of[b] == "root" else index[parent_of[b]] for b in ordered], dtype=int)
    vectors, axes = _bone_geometry(asf, ordered, metres)
    root_axis = _axis_matrix(asf.root.get("orientation", [0, 0, 0]), asf.root.get("axis", "XYZ"),
                             asf.degrees)
    return AsfSkeleton(
        name=asf.name, bones=tuple(ordered), parents=parents, vectors=vectors, axes=axes,
        dofs=tuple(asf.bones[b]["dof"] for b in ordered), root_order=asf.root["order"],
        root_axis=root_axis, root_position=np.asarray(asf.root.get("position", [0, 0, 0])) * metres,
        degrees=asf.degrees, scale=metres, source=where,
    )


def sniff_asf(prefix: str):
    """Whether a file's first bytes can start an ASF file: its first line that is not a ``#``
    comment is a ``:`` keyword (``:version``, ``:name``, ``:units`` ...).

    Returns
    -------
    tuple of (int, str) or None
        The line and the reason it cannot, or None.

    Examples
    --------
    >>> sniff_asf("# a comment\\n:version 1.10\\n") is None
    True
    >>> sniff_asf("hello\\n")
    (1, "not an ASF file: expected a ':' keyword such as ':version' or ':units', got 'hello'")
    """
    for number, line in first_lines(prefix):
        if line.startswith("#"):
            continue
        if not line.startswith(":"):
            return number, (f"not an ASF file: expected a ':' keyword such as ':version' or "
                            f"':units', got {line[:30]!r}")
        return None
    return None


@dataclass
class _AsfSections:
    """What the lines of an ASF file say, gathered section by section (before any checks across
    sections).

    ``bones`` maps a bone's name to its fields as read (``line``, ``name``, ``direction``,
    ``length``, ``axis``, ``dof``); ``hierarchy`` holds ``(parent, children, line)`` entries;
    ``current`` is the bone between its ``begin`` and ``end``.
    """

    where: str
    name: str = ""
    length_unit: float = 1.0
    degrees: bool = True
    root: dict = field(default_factory=dict)
    bones: dict = field(default_factory=dict)
    bone_order: list = field(default_factory=list)
    hierarchy: list = field(default_factory=list)
    seen: set = field(default_factory=set)
    section: str | None = None
    current: dict | None = None
    in_hierarchy: bool = False


def _read_asf_sections(lines, where) -> _AsfSections:
    """Read every line into an :class:`_AsfSections`, each section by its own reader."""
    asf = _AsfSections(where)
    for lineno, raw in enumerate(lines, start=1):
        stripped = raw.split("#", 1)[0].strip()
        if not stripped:
            continue
        parts = stripped.split()
        key = parts[0].lower()
        if key.startswith(":"):
            _start_section(asf, key, parts, lineno)
            continue
        reader = _SECTION_READERS.get(asf.section)
        if reader is not None:    # lines of other sections (:version, :documentation) are skipped
            reader(asf, key, parts, lineno)
    return asf


def _start_section(asf: _AsfSections, key, parts, lineno) -> None:
    if asf.current is not None:
        raise MocapFormatError(asf.where, lineno, f"bone {asf.current.get('name')!r} has no 'end'")
    asf.section = key
    asf.seen.add(key)
    if key == ":name":
        asf.name = " ".join(parts[1:])
    elif key == ":units" and len(parts) > 1:
        raise MocapFormatError(asf.where, lineno, "':units' takes its entries on the lines below")


def _units_line(asf: _AsfSections, key, parts, lineno) -> None:
    where = asf.where
    if key == "length":
        asf.length_unit = _float_token(parts, 1, where, lineno, "units length")
        if asf.length_unit <= 0:
            raise MocapFormatError(where, lineno, f"units length must be positive, got {parts[1]!r}")
    elif key == "angle":
        if len(parts) < 2 or parts[1].lower() not in ("deg", "rad"):
            raise MocapFormatError(where, lineno, "units angle must be 'deg' or 'rad'")
        asf.degrees = parts[1].lower() == "deg"


def _root_line(asf: _AsfSections, key, parts, lineno) -> None:
    where = asf.where
    if key == "order":
        order = tuple(p.lower() for p in parts[1:])
        bad = [p for p in order if p not in _ALL_DOFS[:6]]
        if bad or len(set(order)) != len(order) or not order:
            raise MocapFormatError(
                where, lineno, f"root order must list distinct TX TY TZ RX RY RZ, got {parts[1:]}")
        asf.root["order"] = order
    elif key == "axis":
        if len(parts) != 2 or sorted(parts[1].upper()) != ["X", "Y", "Z"]:
            raise MocapFormatError(where, lineno, f"root axis must be an order like XYZ, got {parts[1:]}")
        asf.root["axis"] = parts[1].upper()
    elif key in ("position", "orientation"):
        asf.root[key] = _floats(parts[1:], 3, where, lineno, f"root {key}")


def _bonedata_line(asf: _AsfSections, key, parts, lineno) -> None:
    where = asf.where
    if key == "begin":
        if asf.current is not None:
            raise MocapFormatError(where, lineno, "'begin' inside a bone (missing 'end')")
        asf.current = {"line": lineno, "dof": ()}
    elif key == "end":
        bone = asf.current
        if bone is None:
            raise MocapFormatError(where, lineno, "'end' without 'begin'")
        for entry in ("name", "direction", "length", "axis"):
            if entry not in bone:
                raise MocapFormatError(where, lineno, f"bone ending here has no {entry!r}")
        if bone["name"] in asf.bones:
            raise MocapFormatError(where, lineno, f"bone {bone['name']!r} defined twice")
        asf.bones[bone["name"]] = bone
        asf.bone_order.append(bone["name"])
        asf.current = None
    elif asf.current is None:
        raise MocapFormatError(where, lineno, f"{parts[0]!r} outside a bone's begin/end")
    else:
        _bone_entry(asf.current, key, parts, where, lineno)


def _bone_entry(bone: dict, key, parts, where, lineno) -> None:
    """One line inside a bone's begin/end; id, limits, bodymass and cofmass are ignored."""
    if key == "name":
        if len(parts) != 2:
            raise MocapFormatError(where, lineno, "bone name must be one word")
        if parts[1].lower() == "root":
            raise MocapFormatError(where, lineno, "a bone cannot be named 'root'")
        bone["name"] = parts[1]
    elif key == "direction":
        bone["direction"] = _floats(parts[1:], 3, where, lineno, "direction")
    elif key == "length":
        bone["length"] = _float_token(parts, 1, where, lineno, "length")
        if len(parts) != 2 or bone["length"] < 0:
            raise MocapFormatError(where, lineno, f"length must be one number >= 0, got {parts[1:]}")
    elif key == "axis":
        if len(parts) != 5 or sorted(parts[4].upper()) != ["X", "Y", "Z"]:
            raise MocapFormatError(
                where, lineno, f"axis must be three angles and an order like XYZ, got {parts[1:]}")
        bone["axis"] = (_floats(parts[1:4], 3, where, lineno, "axis"), parts[4].upper())
    elif key == "dof":
        dof = tuple(p.lower() for p in parts[1:])
        bad = [p for p in dof if p not in _ALL_DOFS]
        if bad or len(set(dof)) != len(dof):
            raise MocapFormatError(
                where, lineno, f"dof must list distinct rx ry rz tx ty tz l, got {parts[1:]}")
        if any(d not in _ROT_DOFS for d in dof):
            raise MocapFormatError(
                where, lineno, f"bone {bone.get('name')!r}: translation/length dofs "
                f"({' '.join(d for d in dof if d not in _ROT_DOFS)}) are not supported")
        bone["dof"] = dof


def _hierarchy_line(asf: _AsfSections, key, parts, lineno) -> None:
    if key == "begin":
        asf.in_hierarchy = True
    elif key == "end":
        asf.in_hierarchy = False
    elif asf.in_hierarchy:
        asf.hierarchy.append((parts[0], parts[1:], lineno))
    else:
        raise MocapFormatError(asf.where, lineno, f"{parts[0]!r} outside the hierarchy's begin/end")


_SECTION_READERS = {":units": _units_line, ":root": _root_line, ":bonedata": _bonedata_line,
                    ":hierarchy": _hierarchy_line}


def _check_asf_complete(asf: _AsfSections, last_line: int) -> None:
    """The file ended outside a bone and held the sections a skeleton needs."""
    if asf.current is not None:
        raise MocapFormatError(asf.where, last_line,
                               f"file ends inside bone {asf.current.get('name')!r} (no 'end')")
    for needed in (":root", ":bonedata", ":hierarchy"):
        if needed not in asf.seen:
            raise MocapFormatError(asf.where, last_line, f"no {needed} section: not an ASF file?")
    if "order" not in asf.root:
        raise MocapFormatError(asf.where, last_line, "the :root section has no 'order'")


def _order_bones(asf: _AsfSections) -> tuple[list, dict]:
    """Bones parents first (breadth first from the root, file order among siblings), and each
    bone's parent (``'root'`` for bones on the root), from the ``:hierarchy`` entries."""
    where = asf.where
    parent_of = {}
    for parent, children, lineno in asf.hierarchy:
        if parent.lower() != "root" and parent not in asf.bones:
            raise MocapFormatError(where, lineno, f"unknown bone {parent!r} in the hierarchy")
        for child in children:
            if child not in asf.bones:
                raise MocapFormatError(where, lineno, f"unknown bone {child!r} in the hierarchy")
            if child in parent_of:
                raise MocapFormatError(where, lineno, f"bone {child!r} has two parents")
            parent_of[child] = "root" if parent.lower() == "root" else parent
    ordered = []
    placed = set()
    frontier = ["root"]
    while frontier:
        next_frontier = []
        for parent in frontier:
            for bone in asf.bone_order:
                if parent_of.get(bone) == parent and bone not in placed:
                    placed.add(bone)
                    ordered.append(bone)
                    next_frontier.append(bone)
        frontier = next_frontier
    missing = [b for b in asf.bone_order if b not in placed]
    if missing:
        raise MocapFormatError(
            where, asf.bones[missing[0]]["line"],
            f"bone {missing[0]!r} is not connected to the root in :hierarchy")
    return ordered, parent_of


def _bone_geometry(asf: _AsfSections, ordered, metres) -> tuple[np.ndarray, np.ndarray]:
    """Each bone's ``direction * length`` in metres (B, 3) and its axis frame ``C`` (B, 3, 3)."""
    vectors = np.zeros((len(ordered), 3))
    axes = np.zeros((len(ordered), 3, 3))
    for k, name in enumerate(ordered):
        bone = asf.bones[name]
        direction = np.asarray(bone["direction"])
        norm = np.linalg.norm(direction)
        if bone["length"] > 0 and norm == 0:
            raise MocapFormatError(asf.where, bone["line"], f"bone {name!r} has a zero direction")
        vectors[k] = (direction / norm if norm > 0 else direction) * bone["length"] * metres
        angles, order = bone["axis"]
        axes[k] = _axis_matrix(angles, order, asf.degrees)
    return vectors, axes


def _float_token(parts, k, where, lineno, what):
    if len(parts) <= k:
        raise MocapFormatError(where, lineno, f"{what}: missing value")
    return _floats([parts[k]], 1, where, lineno, what)[0]


def _floats(tokens, count, where, lineno, what):
    if len(tokens) != count:
        raise MocapFormatError(where, lineno, f"{what} needs {count} numbers, got {len(tokens)}")
    return [finite_number(t, where, lineno, what) for t in tokens]


def load_asf_amc(asf, amc, name=None, frame_rate=CMU_FRAME_RATE) -> Motion:
    """Read an Acclaim AMC motion against its ASF skeleton into a :class:`Motion`
    (:func:`save_asf_amc` writes the pair back).

    The steps: lay out the columns (the root's channels, then each bone's dofs:
    :func:`_amc_layout`), read the frames line by line into one row each (:class:`_AmcFrames`),
    and turn the rows into root positions and local rotations (:func:`_amc_motion`).

    Parameters
    ----------
    asf : AsfSkeleton or str or os.PathLike or bytes
        The skeleton, or an ASF file (path or content) to read with :func:`read_asf`.
    amc : str, os.PathLike or bytes
        A path, or the AMC file's content (``bytes``, or ``str`` holding a newline).
    name : str or None
        Display name for AMC content given as text.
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
    InputError
        For a bad ``frame_rate``.
    """
    frame_rate = check_positive(frame_rate, "frame_rate")
    if not isinstance(asf, AsfSkeleton):
        asf = read_asf(asf)
    text, where = read_text_source(amc, name, sniff=sniff_amc)
    lines = text.splitlines()
    layout = _amc_layout(asf)
    frames = _AmcFrames(asf, layout, where)
    for lineno, raw in enumerate(lines, start=1):
        frames.read_line(raw.strip(), lineno)
    data = frames.finish(len(lines))
    _check_angles(asf, layout, data, frames.degrees, where)
    return _amc_motion(asf, layout, data, frames.degrees, frame_rate, where)


def sniff_amc(prefix: str):
    """Whether a file's first bytes can start an AMC file: after ``#`` comments and ``:`` headers,
    a frame number, then a bone's name and numbers.

    Returns
    -------
    tuple of (int, str) or None
        The line and the reason it cannot, or None.

    Examples
    --------
    >>> sniff_amc("#!OML:ASF x.ASF\\n:FULLY-SPECIFIED\\n:DEGREES\\n1\\nroot 0 0 0\\n") is None
    True
    >>> sniff_amc("#!OML:ASF x.ASF\\nhello world\\n")
    (2, "not an AMC file: expected a frame number, got 'hello world'")
    """
    frame_seen = False
    for number, line in first_lines(prefix):
        if line.startswith(("#", ":")) and not frame_seen:
            continue
        parts = line.split()
        if not frame_seen:
            if not is_count(parts[0]):
                return number, f"not an AMC file: expected a frame number, got {line[:30]!r}"
            frame_seen = True
            continue
        # the frame's first line: a bone and its numbers (a cut-off last line may end anywhere)
        if len(parts) < 2 or not all(_is_number(p) for p in parts[1:-1]):
            return number, (f"not an AMC file: expected a bone and its values after the frame "
                            f"number, got {line[:30]!r}")
        return None
    return None


def _is_number(token: str) -> bool:
    try:
        float(token)
    except ValueError:
        return False
    return True


def _amc_layout(asf: AsfSkeleton) -> dict:
    """Where each line's values go in a frame's row: name -> (first column, count); ``'root'``
    first, then every bone with dofs, in skeleton order."""
    layout = {"root": (0, len(asf.root_order))}
    column = len(asf.root_order)
    for b, bone in enumerate(asf.bones):
        if asf.dofs[b]:
            layout[bone] = (column, len(asf.dofs[b]))
            column += len(asf.dofs[b])
    return layout


class _AmcFrames:
    """The frames of an AMC file, read line by line: a frame number, then one line per bone.

    Each frame becomes one row of ``n_columns`` values (:func:`_amc_layout`); a frame is checked
    to have every bone when the next frame number (or the end of the file) closes it.
    """

    def __init__(self, asf: AsfSkeleton, layout: dict, where: str):
        self.asf, self.layout, self.where = asf, layout, where
        self.n_columns = sum(count for _, count in layout.values())
        self.degrees = asf.degrees
        self.rows = []
        self.current = None       # the row being filled
        self.filled = set()       # the bones it has
        self.frame_no = None
        self.frame_line = None

    def read_line(self, text: str, lineno: int) -> None:
        """One stripped line: blank or comment, a ``:`` header, a frame number or a bone's values."""
        if not text or text.startswith("#"):
            return
        if text.startswith(":"):
            self._header(text, lineno)
            return
        parts = text.split()
        if len(parts) == 1 and is_count(parts[0]):
            self._start_frame(int(parts[0]), lineno)
        elif self.current is None:
            raise MocapFormatError(self.where, lineno, f"expected a frame number, got {text[:30]!r}")
        else:
            self._bone_values(parts, lineno)

    def finish(self, last_line: int) -> np.ndarray:
        """Close the last frame; the frames as an (F, n_columns) array."""
        self._close_frame(last_line)
        if not self.rows:
            raise MocapFormatError(self.where, last_line, "no frames in the AMC file")
        return np.vstack(self.rows)

    def _header(self, text, lineno):
        if self.rows or self.current is not None:
            raise MocapFormatError(self.where, lineno, f"header line {text[:30]!r} after the first frame")
        if text.upper().startswith(":RADIANS"):
            self.degrees = False
        elif text.upper().startswith(":DEGREES"):
            self.degrees = True

    def _start_frame(self, number, lineno):
        self._close_frame(lineno)
        if self.frame_no is not None and number != self.frame_no + 1:
            raise MocapFormatError(
                self.where, lineno, f"frame number {number} does not follow frame {self.frame_no}")
        self.frame_no, self.frame_line = number, lineno
        self.current = np.full(self.n_columns, np.nan)
        self.filled = set()

    def _bone_values(self, parts, lineno):
        bone, values = parts[0], parts[1:]
        if bone not in self.layout:
            known = bone in self.asf.bones
            raise MocapFormatError(
                self.where, lineno, f"bone {bone!r} " + ("has no dofs in the ASF" if known else
                                                         f"is not in the skeleton {self.asf.source}"))
        if bone in self.filled:
            raise MocapFormatError(self.where, lineno,
                                   f"bone {bone!r} appears twice in frame {self.frame_no}")
        start, count = self.layout[bone]
        if len(values) != count:
            raise MocapFormatError(
                self.where, lineno, f"bone {bone!r} needs {count} values, got {len(values)}")
        self.current[start:start + count] = _floats(values, count, self.where, lineno, f"bone {bone!r}")
        self.filled.add(bone)

    def _close_frame(self, lineno):
        if self.current is None:
            return
        missing = [b for b in self.layout if b not in self.filled]
        if missing:
            raise MocapFormatError(
                self.where, lineno, f"frame {self.frame_no} (line {self.frame_line}) has no line for "
                f"bone(s) {', '.join(missing[:5])}{' ...' if len(missing) > 5 else ''}")
        self.rows.append(self.current)


def _check_angles(asf, layout, data, degrees, where) -> None:
    """Rotation dofs within :mod:`~walkfit.mocap._plausibility`'s ``'channel angle'`` range."""
    from walkfit.mocap._plausibility import HUMAN_RANGES

    limit = HUMAN_RANGES["channel angle"].high * (1.0 if degrees else np.pi / 180)
    dofs = {"root": asf.root_order, **{b: asf.dofs[k] for k, b in enumerate(asf.bones)}}
    for bone, (start, _) in layout.items():
        rot = [start + k for k, d in enumerate(dofs[bone]) if d in _ROT_DOFS]
        big = np.abs(data[:, rot]) > limit
        if big.any():
            frame, k = np.argwhere(big)[0]
            raise MocapFormatError(
                where, None, f"frame {frame + 1}: bone {bone!r} has a rotation of "
                f"{data[frame, rot[k]]:g}; rotation dofs must stay within +-{limit:g} "
                f"{'degrees' if degrees else 'radians'}")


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


# --- writing ------------------------------------------------------------------------------------

#: The cgspeed BVH joint names of the CMU conversions and the CMU ASF bone each joint starts
#: (``Hips`` is the root). Each BVH joint sits at its bone's start, like the joints of
#: :meth:`AsfSkeleton.skeleton`; the conversions give ``thorax`` and ``lwrist``/``rwrist`` zero
#: length (``Neck``, ``LeftShoulder``, ``LeftFingerBase``, ... have ``OFFSET 0 0 0``).
CGSPEED_BONES = {
    "Hips": "root",
    "LHipJoint": "lhipjoint", "LeftUpLeg": "lfemur", "LeftLeg": "ltibia", "LeftFoot": "lfoot",
    "LeftToeBase": "ltoes",
    "RHipJoint": "rhipjoint", "RightUpLeg": "rfemur", "RightLeg": "rtibia", "RightFoot": "rfoot",
    "RightToeBase": "rtoes",
    "LowerBack": "lowerback", "Spine": "upperback", "Spine1": "thorax", "Neck": "lowerneck",
    "Neck1": "upperneck", "Head": "head",
    "LeftShoulder": "lclavicle", "LeftArm": "lhumerus", "LeftForeArm": "lradius",
    "LeftHand": "lwrist", "LeftFingerBase": "lhand", "LeftHandIndex1": "lfingers", "LThumb": "lthumb",
    "RightShoulder": "rclavicle", "RightArm": "rhumerus", "RightForeArm": "rradius",
    "RightHand": "rwrist", "RightFingerBase": "rhand", "RightHandIndex1": "rfingers", "RThumb": "rthumb",
}

#: The ``axis`` of CMU's bones (degrees, order XYZ) where it is not ``0 0 0``: the VICON skeleton
#: of CMU's ASF files (these values are those of subject 07's ``07.asf``, rounded to whole degrees).
CMU_BONE_AXES = {
    "lfemur": (0, 0, 20), "ltibia": (0, 0, 20), "lfoot": (-90, 0, 20), "ltoes": (-90, 0, 20),
    "rfemur": (0, 0, -20), "rtibia": (0, 0, -20), "rfoot": (-90, 0, -20), "rtoes": (-90, 0, -20),
    "lhumerus": (180, -30, -90), "lradius": (180, -30, -90), "lwrist": (0, 90, 90),
    "lhand": (0, 90, 90), "lfingers": (0, 90, 90), "lthumb": (-90, 45, 0),
    "rhumerus": (180, 30, 90), "rradius": (180, 30, 90), "rwrist": (0, -90, -90),
    "rhand": (0, -90, -90), "rfingers": (0, -90, -90), "rthumb": (-90, -45, 0),
}

#: CMU's ``:units length``: file units per inch (metres = value * 0.0254 / 0.45).
CMU_LENGTH_UNIT = 0.45

#: Offsets that agree to this (metres) are one point.
_STILL = 1e-12


def save_asf_amc(motion: Motion, asf_path, amc_path, *, bone_names=None, axes=None,
                 dof_tolerance: float = 1e-9, name: str = "walkfit", newline: str = "\n") -> AsfSkeleton:
    """Write a motion as an Acclaim ASF skeleton and AMC motion that :func:`load_asf_amc` reads
    back as the same motion.

    Each joint but the root and the leaves starts a bone; a leaf is the end of its parent's bone
    (as :meth:`AsfSkeleton.skeleton` makes ``<bone>_end``). A bone's vector is the offset of its
    children, which must agree; the root's children must start at the root. A bone's AMC values
    are the Euler angles ``rx ry rz`` of ``M = C^-1 @ L @ C`` (``L`` the joint's local rotation,
    ``C`` the bone's axis frame); its dofs are those whose angle leaves ``±dof_tolerance`` in
    some frame (in CMU's axes a cgspeed BVH's knee turns about x alone: ``dof rx``). Lengths are
    in CMU's units (:data:`CMU_LENGTH_UNIT`), angles in degrees. The AMC frames are numbered
    from 1; read back at the motion's frame rate, the joints named by `bone_names` are where the
    motion's joints are, to rounding (about 1e-9 m) and the angles left out.

    Parameters
    ----------
    motion : Motion
        J joints, joint 0 the root; no per-frame joint offsets (``translations``).
    asf_path, amc_path : str or os.PathLike
        The files to write.
    bone_names : mapping of str to str, optional
        The bone name of each joint (default :data:`CGSPEED_BONES`, so a cgspeed BVH of a CMU
        trial gets CMU's bone names); joints not in it keep their names.
    axes : mapping of str to (float, float, float), optional
        Each bone's ``axis`` angles in degrees, order XYZ, by bone name (default
        :data:`CMU_BONE_AXES`); bones not in it get ``0 0 0``.
    dof_tolerance : float
        Degrees (>= 0): a dof whose angle never leaves ``±dof_tolerance`` is left out. The
        default drops only the angles that are zero to rounding; the cgspeed BVH files, rounded
        to 1e-5 degree, give CMU's own dofs with ``1e-4``.
    name : str
        The ASF's ``:name``.
    newline : str
        Line ending of both files, ``'\\n'`` or ``'\\r\\n'`` (CMU's own files have CRLF).

    Returns
    -------
    AsfSkeleton
        The skeleton written (as :func:`read_asf` reads the file).

    Raises
    ------
    InputError
        For a motion the Acclaim format cannot hold (a joint whose children start at different
        points, a child of the root away from it, per-frame offsets, two joints of one bone
        name) or a bad `newline` or `dof_tolerance`.
    OutputError
        When a file cannot be written (each is written through a temporary file renamed over it:
        :func:`walkfit.mocap._destinations.write_atomic`).
    """
    check_instance(motion, "motion", Motion)
    check_option(newline, "newline", ("\n", "\r\n"))
    dof_tolerance = check_scalar(dof_tolerance, "dof_tolerance", min_val=0.0)
    if motion.translations is not None:
        raise InputError(f"motion {motion.source!r} has per-frame joint offsets, which ASF/AMC "
                         "cannot hold")
    names = CGSPEED_BONES if bone_names is None else dict(bone_names)
    axes = CMU_BONE_AXES if axes is None else dict(axes)
    asf, angles = _asf_of_motion(motion, names, axes, name, dof_tolerance)
    asf_lines = _asf_lines(asf)
    amc_lines = _amc_lines(motion, asf, angles)
    files = ((asf_path, asf_lines, "asf_path"), (amc_path, amc_lines, "amc_path"))
    for path, _, what in files:
        check_destination(path, what)     # both, before either is written
    for path, lines, what in files:
        write_atomic(path, newline.join(lines) + newline, what, newline="")
    return read_asf(asf_path)


def _asf_of_motion(motion: Motion, bone_names, axes, name, dof_tolerance) -> tuple[AsfSkeleton,
                                                                                  np.ndarray]:
    """The skeleton of `motion` as bones, and each bone's ``rx ry rz`` angles, shape (F, B, 3)."""
    sk = motion.skeleton
    children = [[] for _ in range(sk.n_joints)]
    for j in range(1, sk.n_joints):
        children[sk.parents[j]].append(j)
    for c in children[0]:
        if np.abs(sk.offsets[c]).max() > _STILL:
            raise InputError(f"joint {sk.names[c]!r} of {motion.source!r} is away from the root: "
                             "ASF bones on the root start at it")
    bone_joints = [j for j in range(1, sk.n_joints) if children[j]]
    bones = tuple(bone_names.get(sk.names[j], sk.names[j]) for j in bone_joints)
    if len(set(bones)) != len(bones) or "root" in bones:
        raise InputError(f"bone names {bones} of {motion.source!r} repeat or use 'root'")
    index = {j: b for b, j in enumerate(bone_joints)}
    vectors = np.zeros((len(bones), 3))
    for b, j in enumerate(bone_joints):
        ends = sk.offsets[children[j]]
        if np.abs(ends - ends[0]).max() > _STILL:
            raise InputError(f"the children of joint {sk.names[j]!r} of {motion.source!r} start at "
                             "different points: an ASF bone has one end")
        vectors[b] = ends[0]
    frames = np.array([_axis_matrix(axes.get(bone, (0, 0, 0)), "XYZ", True) for bone in bones])
    angles = _xyz_degrees(np.swapaxes(frames, -1, -2) @ motion.local_rotations[:, bone_joints] @ frames)
    turns = np.abs(angles).max(axis=0) > dof_tolerance          # (B, 3): which dofs move
    asf = AsfSkeleton(
        name=name, bones=bones,
        parents=np.array([index.get(sk.parents[j], -1) for j in bone_joints], dtype=int),
        vectors=vectors, axes=frames,
        dofs=tuple(tuple(d for d, t in zip(_ROT_DOFS, turns[b]) if t) for b in range(len(bones))),
        root_order=("tx", "ty", "tz") + _ROT_DOFS, root_axis=np.eye(3), root_position=np.zeros(3),
        degrees=True, scale=0.0254 / CMU_LENGTH_UNIT, source=motion.source)
    return asf, angles


def _numbers(values) -> str:
    return " ".join(f"{v + 0.0:.10g}" for v in values)  # + 0.0: no "-0"


def _xyz_degrees(matrices) -> np.ndarray:
    """Angles (..., 3) in degrees whose ``rx ry rz`` dofs give `matrices` (..., 3, 3)."""
    matrices = np.asarray(matrices)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # gimbal lock: the angles still give the matrix
        angles = Rotation.from_matrix(matrices.reshape(-1, 3, 3)).as_euler("xyz", degrees=True)
    return angles.reshape(matrices.shape[:-2] + (3,))


def _asf_lines(asf: AsfSkeleton) -> list:
    units = 0.0254 / asf.scale
    lines = [":version 1.10", f":name {asf.name}", ":units", "  mass 1.0", f"  length {units:.10g}",
             "  angle deg", ":documentation", f"  written by walkfit from {asf.source}", ":root",
             f"  order {' '.join(d.upper() for d in asf.root_order)}", "  axis XYZ",
             f"  position {_numbers(asf.root_position / asf.scale)}",
             f"  orientation {_numbers(_xyz_degrees(asf.root_axis))}", ":bonedata"]
    for b, bone in enumerate(asf.bones):
        length = np.linalg.norm(asf.vectors[b])
        direction = asf.vectors[b] / length if length > 0 else np.zeros(3)
        lines += ["  begin", f"    id {b + 1}", f"    name {bone}", f"    direction {_numbers(direction)}",
                  f"    length {length / asf.scale:.10g}",
                  f"    axis {_numbers(_xyz_degrees(asf.axes[b]))} XYZ"]
        if asf.dofs[b]:
            lines.append(f"    dof {' '.join(asf.dofs[b])}")
        lines.append("  end")
    lines += [":hierarchy", "  begin"]
    for parent, parent_name in [(-1, "root")] + list(enumerate(asf.bones)):
        kids = [asf.bones[b] for b in np.flatnonzero(asf.parents == parent)]
        if kids:
            lines.append(f"    {parent_name} {' '.join(kids)}")
    return lines + ["  end"]


def _amc_lines(motion: Motion, asf: AsfSkeleton, angles) -> list:
    """The AMC lines: per frame its number, the root's values, each bone's dof angles (F, B, 3)."""
    root = np.hstack([motion.root_positions / asf.scale, _xyz_degrees(motion.local_rotations[:, 0])])
    kept = [(bone, [_ROT_DOFS.index(d) for d in dofs]) for bone, dofs in zip(asf.bones, asf.dofs)]
    lines = [":FULLY-SPECIFIED", ":DEGREES"]
    for f in range(motion.n_frames):
        lines += [str(f + 1), f"root {_numbers(root[f])}"]
        lines += [f"{bone} {_numbers(angles[f, b, dofs])}" for b, (bone, dofs) in enumerate(kept) if dofs]
    return lines
