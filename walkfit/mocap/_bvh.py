"""BVH (Biovision hierarchy) files: :func:`load_bvh` reads one into a :class:`~walkfit.mocap.Motion`,
:func:`save_bvh` writes any motion (a clip, a procedural walk) as one.

Supported: any rotation order per joint (the channels' order, applied intrinsically, i.e.
``Zrotation Yrotation Xrotation`` gives ``R = Rz @ Ry @ Rx``), End Sites (they become joints with
no channels, named ``<parent>_End``), any frame time, position channels on any joint (their
values replace the joint's OFFSET, as Blender and MotionBuilder read them), LF or CRLF line
endings. Units are converted to metres (see :func:`guess_scale`); +Y is taken as up, as in
every common BVH exporter.

CMU's cgspeed BVH conversions: frame 0 is a reference pose (:func:`reference_frame_count`;
:func:`walkfit.mocap.load_motion` drops it, so BVH frame k+1 = AMC frame k); and their ``Neck``,
``LeftShoulder`` and ``RightShoulder`` joints have ``OFFSET 0 0 0``, i.e. the ASF's ``thorax``
bone length (about 12 cm) is missing. Every joint turns exactly as in the AMC and legs and
spine agree to microns, but everything above the thorax sits that much lower relative to the
root than in the AMC of the same trial. Prefer the AMC when both exist.

Every problem in a file raises :class:`walkfit.errors.MocapFormatError` with the file and line.
Memory is bounded by the file's size: the ``Frames:`` header is checked against the data, never
used to preallocate.
"""
from __future__ import annotations

import re
import warnings

import numpy as np
from scipy.spatial.transform import Rotation

from walkfit._validation import check_array, check_positive
from walkfit.errors import InputError, InputTypeError, MocapFormatError
from walkfit.mocap._destinations import write_atomic
from walkfit.mocap._motion import SNIFF_BYTES, Motion, first_lines, read_text_source
from walkfit.mocap._tokens import finite_number, is_count, scale_option
from walkfit.walk._skeleton import Skeleton

#: Metres per file unit for the units :func:`guess_scale` chooses between.
UNIT_SCALES = {
    "metre": 1.0,
    "centimetre": 0.01,
    "millimetre": 0.001,
    "inch": 0.0254,
    "cmu (0.45 inch)": 0.0254 / 0.45,
}
#: Rest-pose vertical joint extent (m) of a typical adult: the target of :func:`guess_scale`.
TYPICAL_EXTENT_M = 1.5

_CHANNELS = {
    "xposition": ("pos", 0), "yposition": ("pos", 1), "zposition": ("pos", 2),
    "xrotation": ("rot", "x"), "yrotation": ("rot", "y"), "zrotation": ("rot", "z"),
}
_MAX_CHANNELS_PER_JOINT = 6


def guess_scale(skeleton_offsets: np.ndarray, parents: np.ndarray) -> float:
    """Metres per file unit, chosen from :data:`UNIT_SCALES` by the rest pose's height.

    The rest pose (all rotations identity) is built from the offsets; its vertical extent in
    file units, times each candidate scale, is compared with :data:`TYPICAL_EXTENT_M` on a log
    scale and the closest candidate wins. CMU's cgspeed BVH (extent about 25 units) gives
    ``0.0254 / 0.45``; a skeleton in centimetres (about 150) gives 0.01.

    Parameters
    ----------
    skeleton_offsets : ndarray, shape (J, 3)
    parents : ndarray, shape (J,)

    Returns
    -------
    float

    Examples
    --------
    >>> import numpy as np
    >>> offs = np.array([[0, 0, 0], [0, 80.0, 0], [0, -90.0, 0]])
    >>> guess_scale(offs, np.array([-1, 0, 0]))
    0.01
    """
    offsets = np.asarray(skeleton_offsets, dtype=float)
    rest = np.zeros_like(offsets)
    for j in range(1, len(offsets)):
        rest[j] = rest[parents[j]] + offsets[j]
    extent = float(np.ptp(rest[:, 1])) if len(rest) else 0.0
    if extent <= 0:
        extent = float(np.max(np.linalg.norm(rest, axis=1), initial=0.0))
    if extent <= 0:
        return 1.0
    scales = np.array(list(UNIT_SCALES.values()))
    best = np.argmin(np.abs(np.log(extent * scales / TYPICAL_EXTENT_M)))
    return float(scales[best])


def _rotation_matrices(angles_deg: np.ndarray, axes: list[str]) -> np.ndarray:
    """Intrinsic composition of single-axis rotations: (F, n) degrees -> (F, 3, 3)."""
    out = np.tile(np.eye(3), (angles_deg.shape[0], 1, 1))
    for k, axis in enumerate(axes):
        out = out @ Rotation.from_euler(axis, angles_deg[:, k:k + 1], degrees=True).as_matrix()
    return out


def load_bvh(source, name=None, scale="auto") -> Motion:
    """Read a BVH file into a :class:`Motion` (metres, +Y up).

    Parameters
    ----------
    source : str, os.PathLike or bytes
        A path, or the file's content (``bytes``, or ``str`` holding a newline).
    name : str or None
        Display name for content given as text (errors say ``'<upload NAME>'``).
    scale : float or 'auto'
        Metres per file unit; ``'auto'`` (default) uses :func:`guess_scale`.

    Returns
    -------
    Motion
        All the file's frames (for CMU's cgspeed files, frame 0 is the conversion's reference
        pose; see :func:`reference_frame_count`). ``source`` is ``'file:<path>'`` or the upload name.

    Raises
    ------
    MocapFormatError
        For any defect of the file, naming the file and line.
    InputError
        For a bad ``scale``.

    Examples
    --------
    >>> text = '''HIERARCHY
    ... ROOT Hips
    ... {
    ...   OFFSET 0 0 0
    ...   CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation
    ...   End Site
    ...   {
    ...     OFFSET 0 1 0
    ...   }
    ... }
    ... MOTION
    ... Frames: 2
    ... Frame Time: 0.01
    ... 0 1 0 0 0 0
    ... 0 1 0 90 0 0
    ... '''
    >>> m = load_bvh(text, scale=1.0)
    >>> m.skeleton.names, m.n_frames, m.frame_rate
    (('Hips', 'Hips_End'), 2, 100.0)
    >>> np.round(m.positions()[1, 1], 6).tolist()   # the 90 deg Z turn tips the end site to -x
    [-1.0, 1.0, 0.0]
    """
    scale_value = scale_option(scale)
    text, where = read_text_source(source, name, sniff=sniff_bvh)
    _sniff_first_frame(text, where)
    lines = text.splitlines()
    names, parents, offsets, channels, motion_line = _parse_hierarchy(lines, where)
    n_channels = sum(len(c) for c in channels)
    data, frame_time = _parse_motion(lines, motion_line, n_channels, where)

    offsets = np.asarray(offsets, dtype=float)
    parents = np.asarray(parents, dtype=int)
    if scale_value is None:
        scale_value = guess_scale(offsets, parents)
    _check_angles(data, channels, motion_line, where)
    rotations, translations, moved = _apply_channels(data, channels, offsets)
    translations *= scale_value
    root_positions = translations[:, 0].copy()
    skel_offsets = offsets * scale_value
    skel_offsets[0] = 0.0
    extra = None
    if moved[1:].any():
        extra = translations
        extra[:, 0] = 0.0
    skeleton = Skeleton(tuple(names), parents, skel_offsets)
    src = f"file:{where}" if not where.startswith("<") else where
    return Motion(skeleton, root_positions, rotations, frame_rate_from_time(frame_time), src, extra)



def _check_angles(data, channels, motion_line, where) -> None:
    """Rotation channels within :mod:`~walkfit.mocap._plausibility`'s ``'channel angle'`` range."""
    from walkfit.mocap._plausibility import HUMAN_RANGES

    rot = np.array([kind == "rot" for chans in channels for kind, _ in chans], dtype=bool)
    if not rot.any():
        return
    limit = HUMAN_RANGES["channel angle"].high
    big = np.abs(data[:, rot]) > limit
    if big.any():
        frame, k = np.argwhere(big)[0]
        value = data[frame, np.flatnonzero(rot)[k]]
        raise MocapFormatError(
            where, motion_line + 4 + frame, f"frame {frame + 1} has a rotation of {value:g} "
            f"degrees; rotation channels must stay within +-{limit:g} degrees")


_MOTION_LINE = re.compile(r"^[ \t]*MOTION[ \t\r]*$", re.MULTILINE | re.IGNORECASE)


def _sniff_first_frame(text: str, where: str) -> None:
    """Refuse a file whose first motion frame holds no numbers before splitting it into lines.

    A real hierarchy followed by junk passes :func:`sniff_bvh`; reading the :data:`SNIFF_BYTES`
    after ``MOTION`` (its two header lines, then the first frame) refuses it without holding
    every line of the junk.
    """
    found = _MOTION_LINE.search(text)
    if found is None:
        return
    window = text[found.end(): found.end() + SNIFF_BYTES]
    lines = window.splitlines()[1:]        # [0]: the rest of the MOTION line
    if not window.endswith(("\n", "\r")):
        lines = lines[:-1]                  # cut off by the window
    numbered = [(k, line.split()) for k, line in enumerate(lines) if line.strip()]
    if len(numbered) < 3:
        return
    k, parts = numbered[2]
    bad = next((p for p in parts if not _is_float(p)), None)
    if bad is not None:
        line = text.count("\n", 0, found.start()) + 2 + k
        raise MocapFormatError(where, line, f"value {bad[:30]!r} is not a number")


def sniff_bvh(prefix: str):
    """Whether a file's first bytes can start a BVH file: its first word is ``HIERARCHY``.

    Returns
    -------
    tuple of (int, str) or None
        The line and the reason it cannot, or None (blank prefixes pass: the reader names them).

    Examples
    --------
    >>> sniff_bvh("HIERARCHY\\nROOT Hips\\n") is None
    True
    >>> sniff_bvh("\\nhello world\\n")
    (2, "expected 'HIERARCHY' at the start of a BVH file, got 'hello'")
    """
    for number, line in first_lines(prefix, limit=1):
        word = line.split()[0]
        if word.upper() != "HIERARCHY":
            return number, f"expected 'HIERARCHY' at the start of a BVH file, got {word[:30]!r}"
    return None


def _apply_channels(data: np.ndarray, channels, offsets: np.ndarray):
    """Each joint's rotation and translation per frame from its channels' columns of ``data``.

    Returns
    -------
    rotations : ndarray, shape (F, J, 3, 3)
        The rotation channels composed in their order (identity for joints without any).
    translations : ndarray, shape (F, J, 3)
        The OFFSET, with any position channel's value in place of its coordinate (file units).
    moved : ndarray of bool, shape (J,)
        Which joints have position channels.
    """
    n_frames, n_joints = data.shape[0], len(channels)
    rotations = np.tile(np.eye(3), (n_frames, n_joints, 1, 1))
    translations = np.tile(offsets, (n_frames, 1, 1))
    moved = np.zeros(n_joints, dtype=bool)
    col = 0
    for j, chans in enumerate(channels):
        rot_axes, rot_cols = [], []
        for kind, what in chans:
            if kind == "rot":
                rot_axes.append(what)
                rot_cols.append(col)
            else:
                translations[:, j, what] = data[:, col]
                moved[j] = True
            col += 1
        if rot_axes:
            rotations[:, j] = _rotation_matrices(data[:, rot_cols], rot_axes)
    return rotations, translations, moved

def frame_rate_from_time(frame_time: float) -> float:
    """Frames per second from a BVH ``Frame Time``, snapped to a whole rate when within 0.01 %.

    Files store rounded frame times (``.0083333``); 120.0005 fps is meant as 120 fps.

    Examples
    --------
    >>> frame_rate_from_time(0.0083333)
    120.0
    >>> frame_rate_from_time(0.03)
    33.333333333333336
    """
    rate = 1.0 / float(frame_time)
    whole = round(rate)
    if whole > 0 and abs(rate - whole) <= 1e-4 * rate:
        return float(whole)
    return rate


def _parse_hierarchy(lines, where):
    """Parse HIERARCHY up to MOTION; returns names, parents, offsets, channels, motion line index.

    The text before ``MOTION`` is split into tokens with their lines (:func:`_hierarchy_tokens`)
    and read by a :class:`_HierarchyParser`, one method per keyword.
    """
    tokens, motion_line = _hierarchy_tokens(lines)
    if not tokens or tokens[0][0].upper() != "HIERARCHY":
        line = tokens[0][1] if tokens else 1
        raise MocapFormatError(where, line, "expected 'HIERARCHY' at the start of a BVH file")
    parser = _HierarchyParser(tokens, where, len(lines))
    parser.parse()
    if motion_line is None:
        raise MocapFormatError(where, len(lines), "no MOTION section")
    return parser.names, parser.parents, parser.offsets, parser.channels, motion_line


def _hierarchy_tokens(lines):
    """The whitespace-separated tokens before the ``MOTION`` line, each with its 1-based line, and
    the index of that line (None when there is none)."""
    tokens = []
    for i, line in enumerate(lines):
        parts = line.split()
        if parts and parts[0].upper() == "MOTION":
            return tokens, i
        tokens.extend((p, i + 1) for p in parts)
    return tokens, None


class _HierarchyParser:
    """Reads the hierarchy's tokens (after ``HIERARCHY``) into joints, one method per keyword.

    A ``ROOT``, ``JOINT`` or ``End Site`` is *pending* until its ``{`` makes it a joint; the
    stack holds the joints whose braces are open. ``offsets`` and ``channels`` are filled per
    joint by ``OFFSET`` and ``CHANNELS``.
    """

    def __init__(self, tokens, where, last_line):
        self.tokens, self.where, self.last_line = tokens, where, last_line
        self.names, self.parents, self.offsets, self.channels = [], [], [], []
        self.stack = []
        self.pending = None       # (name, parent) awaiting '{'
        self.seen_root = False
        self.pos = 1

    def parse(self) -> None:
        keywords = {"ROOT": self._joint, "JOINT": self._joint, "END": self._end_site,
                    "OFFSET": self._offset, "CHANNELS": self._channels}
        while self.pos < len(self.tokens):
            tok, line = self.tokens[self.pos]
            if tok == "{":
                self._open(line)
            elif tok == "}":
                self._close(line)
            elif tok.upper() in keywords:
                keywords[tok.upper()](tok.upper(), line)
            else:
                raise MocapFormatError(self.where, line, f"unexpected token {tok!r} in the hierarchy")
        if self.pending is not None or self.stack:
            raise MocapFormatError(self.where, self.tokens[-1][1],
                                   "file ends inside the hierarchy (missing '}')")
        if not self.names:
            raise MocapFormatError(self.where, self.tokens[0][1], "the hierarchy holds no ROOT")

    def _need(self, count, what):
        """At least ``count`` more tokens after the current one."""
        if self.pos + count >= len(self.tokens):
            line = self.tokens[-1][1] if self.tokens else self.last_line
            raise MocapFormatError(self.where, line, f"file ends inside the hierarchy: expected {what}")

    def _joint(self, key, line):
        where = self.where
        if key == "ROOT" and (self.seen_root or self.stack):
            raise MocapFormatError(where, line, "only one ROOT is supported")
        if key == "JOINT" and not self.stack:
            raise MocapFormatError(where, line, "JOINT outside of the ROOT's braces")
        if self.pending is not None:
            raise MocapFormatError(where, line, f"expected '{{' after {self.pending[0]!r}")
        self._need(1, "a joint name")
        name = self.tokens[self.pos + 1][0]
        if name in self.names:
            raise MocapFormatError(where, line, f"joint name {name!r} appears twice")
        self.pending = (name, self.stack[-1] if self.stack else -1)
        self.seen_root = True
        self.pos += 2

    def _end_site(self, key, line):
        if not self.stack:
            raise MocapFormatError(self.where, line, "End Site outside of a joint")
        self._need(1, "'Site'")
        site = self.tokens[self.pos + 1][0]
        if site.upper() != "SITE":
            raise MocapFormatError(self.where, line, f"expected 'End Site', got 'End {site}'")
        base = f"{self.names[self.stack[-1]]}_End"
        name, k = base, 2
        while name in self.names:
            name, k = f"{base}{k}", k + 1
        self.pending = (name, self.stack[-1])
        self.pos += 2

    def _open(self, line):
        if self.pending is None:
            raise MocapFormatError(self.where, line, "'{' without a ROOT, JOINT or End Site before it")
        self.names.append(self.pending[0])
        self.parents.append(self.pending[1])
        self.offsets.append(None)
        self.channels.append([])
        self.stack.append(len(self.names) - 1)
        self.pending = None
        self.pos += 1

    def _close(self, line):
        if not self.stack:
            raise MocapFormatError(self.where, line, "unbalanced '}'")
        j = self.stack.pop()
        if self.offsets[j] is None:
            raise MocapFormatError(self.where, line, f"joint {self.names[j]!r} has no OFFSET")
        self.pos += 1

    def _offset(self, key, line):
        if not self.stack or self.pending is not None:
            raise MocapFormatError(self.where, line, "OFFSET outside of a joint's braces")
        self._need(3, "three OFFSET numbers")
        self.offsets[self.stack[-1]] = [finite_number(t, self.where, ln, "OFFSET value")
                                        for t, ln in self.tokens[self.pos + 1: self.pos + 4]]
        self.pos += 4

    def _channels(self, key, line):
        where = self.where
        if not self.stack or self.pending is not None:
            raise MocapFormatError(where, line, "CHANNELS outside of a joint's braces")
        self._need(1, "the channel count")
        count_tok = self.tokens[self.pos + 1][0]
        if not is_count(count_tok) or int(count_tok) > _MAX_CHANNELS_PER_JOINT:
            raise MocapFormatError(
                where, line,
                f"channel count must be an integer 0..{_MAX_CHANNELS_PER_JOINT}, got {count_tok!r}")
        count = int(count_tok)
        self._need(1 + count, f"{count} channel names")
        chans = []
        for t, ln in self.tokens[self.pos + 2: self.pos + 2 + count]:
            spec = _CHANNELS.get(t.lower())
            if spec is None:
                raise MocapFormatError(
                    where, ln, f"unknown channel {t!r} (expected e.g. Xposition or Zrotation); "
                    f"is the CHANNELS count {count} right?")
            if spec in chans:
                raise MocapFormatError(where, ln, f"channel {t!r} appears twice for one joint")
            chans.append(spec)
        self.channels[self.stack[-1]] = chans
        self.pos += 2 + count


def _parse_motion(lines, motion_line, n_channels, where):
    """Parse the MOTION section: (F, C) data array and the frame time."""
    i = motion_line + 1
    header = {}
    for key in ("frames", "frame time"):
        while i < len(lines) and not lines[i].strip():
            i += 1
        if i >= len(lines):
            raise MocapFormatError(where, len(lines), f"file ends before the '{key.title()}:' line")
        label, sep, value = lines[i].partition(":")
        if not sep or label.strip().lower() != key:
            raise MocapFormatError(where, i + 1,
                                   f"expected '{key.title()}: ...', got {lines[i].strip()[:40]!r}")
        header[key] = (value.strip(), i + 1)
        i += 1
    frames_tok, frames_line = header["frames"]
    if not is_count(frames_tok):
        raise MocapFormatError(where, frames_line, f"Frames must be a whole number, got {frames_tok!r}")
    n_frames = int(frames_tok)
    if n_frames < 1:
        raise MocapFormatError(where, frames_line, "Frames is 0: the file holds no motion")
    ft_tok, ft_line = header["frame time"]
    frame_time = finite_number(ft_tok, where, ft_line, "Frame Time")
    if frame_time <= 0:
        raise MocapFormatError(where, ft_line, f"Frame Time must be positive, got {ft_tok!r}")
    rows = []
    for k in range(i, len(lines)):
        parts = lines[k].split()
        if not parts:
            continue
        if len(rows) >= n_frames:
            raise MocapFormatError(
                where, k + 1, f"more motion lines than 'Frames: {n_frames}' (line {frames_line}) says")
        if len(parts) != n_channels:
            raise MocapFormatError(
                where, k + 1, f"frame {len(rows) + 1} has {len(parts)} values; the hierarchy "
                f"declares {n_channels} channels")
        try:
            row = np.array(parts, dtype=float)
        except ValueError:
            bad = next(p for p in parts if not _is_float(p))
            raise MocapFormatError(where, k + 1, f"value {bad!r} is not a number") from None
        if not np.all(np.isfinite(row)):
            bad = parts[int(np.flatnonzero(~np.isfinite(row))[0])]
            raise MocapFormatError(where, k + 1, f"value {bad!r} is not finite (NaN or inf)")
        rows.append(row)
    if len(rows) != n_frames:
        raise MocapFormatError(
            where, len(lines), f"'Frames: {n_frames}' (line {frames_line}) but the file holds "
            f"{len(rows)} motion lines (truncated?)")
    data = np.vstack(rows) if n_channels else np.zeros((n_frames, 0))
    return data, frame_time


def _is_float(token):
    try:
        float(token)
    except ValueError:
        return False
    return True


def reference_frame_count(motion: Motion, max_frames: int = 10) -> int:
    """How many leading frames are a conversion's reference or blank poses, not captured motion.

    CMU's cgspeed BVH files start with a reference pose whose every rotation angle is a whole
    number of degrees (all zero except a few leg, neck and arm angles); some (``07_12``) follow
    it with an all-zero frame. Captured frames never have all-integer angles. This counts the
    leading frames (at most ``max_frames``) whose Euler angles (ZYX, degrees) are all whole
    numbers to 1e-4 degree; it is 0 when every frame is like that (a synthetic clip).

    Parameters
    ----------
    motion : Motion
    max_frames : int
        Look no further than this many frames.

    Returns
    -------
    int
    """
    def all_integer(frame):
        eul = Rotation.from_matrix(motion.local_rotations[frame].reshape(-1, 3, 3)).as_euler(
            "ZYX", degrees=True)
        return bool(np.all(np.abs(eul - np.round(eul)) < 1e-4))

    count = 0
    while count < min(max_frames, motion.n_frames) and all_integer(count):
        count += 1
    if count >= min(max_frames, motion.n_frames):
        return 0  # no captured frame within reach: a synthetic or hand-made clip
    return count


# ----------------------------------------------------------------------------------------------
# Writing: any motion to BVH text
# ----------------------------------------------------------------------------------------------
# The file is in metres, +Y up, with ``Xposition Yposition Zposition Zrotation Xrotation
# Yrotation`` on the root and ``Zrotation Xrotation Yrotation`` on every other joint (the order
# most tools write). A leaf joint named ``<parent>_End`` (as the reader names End Sites) is
# written as an End Site; any other leaf is written as a joint with a zero-length End Site, so
# its name survives. No reference pose is added: frame k of the file is frame k of the motion.

_WRITE_ORDER = "ZXY"
_ROT_CHANNELS = "Zrotation Xrotation Yrotation"


def _fmt(values) -> str:
    return " ".join(f"{v + 0.0:.10g}" for v in values)  # + 0.0: no "-0"


def bvh_text(skeleton: Skeleton, local_rotations, root_positions, frame_rate: float,
             translations=None) -> str:
    """The BVH text of a motion given as arrays (what :func:`save_bvh` writes).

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
    >>> sk = Skeleton(("root", "root_End"), [-1, 0], [[0, 0, 0], [0, 1.0, 0]])
    >>> text = bvh_text(sk, np.tile(np.eye(3), (1, 2, 1, 1)), np.zeros((1, 3)), 100.0)
    >>> print(text.splitlines()[1], text.splitlines()[-2:])
    ROOT root ['Frame Time: 0.01', '0 0 0 0 0 0']
    """
    rot, root, tr = _checked_arrays(skeleton, local_rotations, root_positions, translations)
    frame_rate = check_positive(frame_rate, "frame_rate")
    lines, order = _hierarchy_lines(skeleton, tr is not None)
    data = _channel_rows(rot, root, tr, order)
    lines.extend(["MOTION", f"Frames: {rot.shape[0]}", f"Frame Time: {1.0 / frame_rate:.10g}"])
    lines.extend(_fmt(row) for row in data)
    return "\n".join(lines) + "\n"


def _checked_arrays(skeleton: Skeleton, local_rotations, root_positions, translations):
    """The motion's rotations (F, J, 3, 3), root positions (F, 3) and translations (F, J, 3)
    or None, checked against the skeleton: at least one frame, every value finite."""
    n_joints = skeleton.n_joints
    rot = check_array(local_rotations, "local_rotations", shape=("F", n_joints, 3, 3), finite=False)
    root = check_array(root_positions, "root_positions", shape=(rot.shape[0], 3), finite=False)
    if rot.shape[0] < 1:
        raise InputError("the motion has no frames")
    if not (np.all(np.isfinite(rot)) and np.all(np.isfinite(root))):
        raise InputError("the motion holds NaN or inf")
    tr = None
    if translations is not None:
        tr = check_array(translations, "translations", shape=(rot.shape[0], n_joints, 3))
    return rot, root, tr


def _hierarchy_lines(skeleton: Skeleton, with_translations: bool) -> tuple[list, list]:
    """The HIERARCHY section's lines, and the joints that have channels in file order."""
    n_joints, parents, names = skeleton.n_joints, skeleton.parents, skeleton.names
    children = [[] for _ in range(n_joints)]
    for j in range(1, n_joints):
        children[parents[j]].append(j)
    end_site = [not children[j] and j > 0 and not with_translations
                and names[j] == f"{names[parents[j]]}_End" for j in range(n_joints)]
    lines = ["HIERARCHY"]
    order = []
    stack = [("open", 0, 0)]  # iterative depth-first walk: no recursion limit on deep skeletons
    while stack:
        action, j, depth = stack.pop()
        pad = "\t" * depth
        if action == "close":
            if not children[j]:
                lines.extend([f"{pad}\tEnd Site", f"{pad}\t{{", f"{pad}\t\tOFFSET 0 0 0", f"{pad}\t}}"])
            lines.append(f"{pad}}}")
        elif end_site[j]:
            lines.extend([f"{pad}End Site", f"{pad}{{", f"{pad}\tOFFSET {_fmt(skeleton.offsets[j])}",
                          f"{pad}}}"])
        else:
            keyword = "ROOT" if j == 0 else "JOINT"
            offset = np.zeros(3) if j == 0 else skeleton.offsets[j]
            lines.extend([f"{pad}{keyword} {names[j]}", f"{pad}{{", f"{pad}\tOFFSET {_fmt(offset)}"])
            if j == 0 or with_translations:
                lines.append(f"{pad}\tCHANNELS 6 Xposition Yposition Zposition {_ROT_CHANNELS}")
            else:
                lines.append(f"{pad}\tCHANNELS 3 {_ROT_CHANNELS}")
            order.append(j)
            stack.append(("close", j, depth))
            stack.extend(("open", c, depth + 1) for c in reversed(children[j]))
    return lines, order


def _channel_rows(rot, root, tr, order) -> np.ndarray:
    """The MOTION section's values, shape (F, channels): per joint of `order` its positions
    (the root's, or its translations) then its ``Z X Y`` Euler angles in degrees."""
    n_frames = rot.shape[0]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # gimbal lock: angles still reproduce R
        euler = Rotation.from_matrix(rot[:, order].reshape(-1, 3, 3)).as_euler(
            _WRITE_ORDER, degrees=True).reshape(n_frames, len(order), 3)
    columns = []
    for k, j in enumerate(order):
        if j == 0:
            columns.append(root)
        elif tr is not None:
            columns.append(tr[:, j])
        columns.append(euler[:, k])
    return np.concatenate(columns, axis=1)


def save_bvh(motion, path=None):
    """Write a motion as a BVH file that :func:`load_bvh` reads back as the same motion.

    Parameters
    ----------
    motion : Motion or WalkCycle
        Anything with ``skeleton``, ``local_rotations``, ``root_positions`` and ``frame_rate``
        (a mocap :class:`~walkfit.mocap.Motion`, a procedural :class:`~walkfit.walk.WalkCycle`
        or :class:`~walkfit.directing.ManyStepWalk`); per-frame ``translations`` when it has them.
    path : str, os.PathLike or None
        Where to write; ``None`` returns the text instead.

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

    Examples
    --------
    >>> sk = Skeleton(("root", "root_End"), [-1, 0], [[0, 0, 0], [0, 1.0, 0]])
    >>> motion = Motion(sk, np.zeros((2, 3)), np.tile(np.eye(3), (2, 2, 1, 1)), 100.0, "example")
    >>> load_bvh(save_bvh(motion), scale=1.0).positions()[1, 1].tolist()
    [0.0, 1.0, 0.0]
    """
    missing = [a for a in ("skeleton", "local_rotations", "root_positions", "frame_rate")
               if not hasattr(motion, a)]
    if missing:
        raise InputTypeError(
            f"save_bvh: {type(motion).__name__} has no {', '.join(missing)}; pass a Motion "
            "or WalkCycle (a ReferenceWalk's .motion is a Motion)")
    text = bvh_text(motion.skeleton, motion.local_rotations, motion.root_positions,
                    motion.frame_rate, getattr(motion, "translations", None))
    if path is None:
        return text
    return write_atomic(path, text, "path")
