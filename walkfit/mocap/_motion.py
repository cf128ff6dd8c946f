"""The motion type every reader returns: a skeleton with per-frame root translation and rotations.

A :class:`Motion` is format-neutral: BVH, ASF/AMC and exported procedural walks all become one.
Units are metres, +Y is up; joint ``j``'s rest offset is in its parent's frame, and forward
kinematics is :func:`walkfit.walk.forward_kinematics` (``R_g[j] = R_g[p] @ R_l[j]``,
``x[j] = x[p] + R_g[p] @ offset[j]``).
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from walkfit._validation import check_array, check_positive
from walkfit.errors import InputError, InputTypeError, MocapFormatError
from walkfit.walk._frames import TimedFrames
from walkfit.walk._skeleton import Skeleton, forward_kinematics


@dataclass(frozen=True, eq=False)
class Motion(TimedFrames):
    """A skeletal motion: skeleton, root translation and local joint rotations per frame.

    Attributes
    ----------
    skeleton : Skeleton
        Joint names, parents (parent before child) and rest offsets in metres.
    root_positions : ndarray, shape (F, 3)
        World position of joint 0 per frame, metres.
    local_rotations : ndarray, shape (F, J, 3, 3)
        Rotation of each joint relative to its parent's frame (joint 0: relative to the world).
    frame_rate : float
        Frames per second (> 0).
    source : str
        Where the motion came from, e.g. ``'file:/data/07_01.bvh'`` or ``'<upload 07_01.bvh>'``.
    translations : ndarray of shape (F, J, 3) or None
        Per-frame local offsets for files that animate joint positions (BVH position channels
        on non-root joints). ``None`` (the usual case) means the skeleton's fixed offsets.

    ``n_frames`` (F) and ``duration`` (seconds) are every motion container's
    (:class:`walkfit.walk._frames.TimedFrames`).

    Examples
    --------
    >>> import numpy as np
    >>> from walkfit.walk._skeleton import Skeleton
    >>> sk = Skeleton(("root", "tip"), np.array([-1, 0]), np.array([[0, 0, 0], [0, 1.0, 0]]))
    >>> m = Motion(sk, np.zeros((2, 3)), np.tile(np.eye(3), (2, 2, 1, 1)), 120.0, "example")
    >>> m.positions()[1, 1].tolist()
    [0.0, 1.0, 0.0]
    >>> m.n_frames, round(m.duration, 4)
    (2, 0.0167)
    """

    skeleton: Skeleton
    root_positions: np.ndarray
    local_rotations: np.ndarray
    frame_rate: float
    source: str = ""
    translations: np.ndarray | None = None
    _frame_array = "root_positions"

    def __post_init__(self):
        root = check_array(self.root_positions, "root_positions", shape=("F", 3), finite=False)
        n_frames, n_joints = root.shape[0], self.skeleton.n_joints
        rot = check_array(self.local_rotations, "local_rotations", shape=(n_frames, n_joints, 3, 3),
                          finite=False)
        object.__setattr__(self, "root_positions", root)
        object.__setattr__(self, "local_rotations", rot)
        object.__setattr__(self, "frame_rate", check_positive(self.frame_rate, "frame_rate"))
        if self.translations is not None:
            tr = check_array(self.translations, "translations", shape=(n_frames, n_joints, 3),
                             finite=False)
            object.__setattr__(self, "translations", tr)

    def positions(self) -> np.ndarray:
        """World joint positions by forward kinematics, shape (F, J, 3), metres."""
        return self.forward()[0]

    def forward(self) -> tuple[np.ndarray, np.ndarray]:
        """Positions (F, J, 3) and global rotations (F, J, 3, 3) by forward kinematics."""
        if self.translations is None:
            return forward_kinematics(self.skeleton, self.local_rotations, self.root_positions)
        parents = self.skeleton.parents
        rot = self.local_rotations
        glob = np.empty_like(rot)
        pos = np.empty(rot.shape[:2] + (3,))
        glob[:, 0] = rot[:, 0]
        pos[:, 0] = self.root_positions
        for j in range(1, self.skeleton.n_joints):
            p = parents[j]
            glob[:, j] = glob[:, p] @ rot[:, j]
            pos[:, j] = pos[:, p] + np.einsum("fij,fj->fi", glob[:, p], self.translations[:, j])
        return pos, glob

    def frames(self, start: int, stop: int | None = None) -> Motion:
        """The motion restricted to frames ``start:stop`` (Python slice semantics, non-empty)."""
        sl = slice(start, stop)
        root = self.root_positions[sl]
        if root.shape[0] == 0:
            raise InputError(
                f"frames({start}, {stop}) selects no frame of a motion with {self.n_frames} frames"
            )
        tr = None if self.translations is None else self.translations[sl]
        return Motion(self.skeleton, root, self.local_rotations[sl], self.frame_rate,
                      self.source, tr)


#: How much of a file :func:`read_text_source` reads to tell whether it is the expected format.
SNIFF_BYTES = 4096
_BOM = "\ufeff"


def _sniff(prefix, sniff, where) -> None:
    """Refuse content whose first bytes (or characters) ``sniff`` says are not its format."""
    if sniff is None:
        return
    if isinstance(prefix, bytes):
        if b"\x00" in prefix:
            raise MocapFormatError(where, None, "binary data (NUL bytes): not a text motion file")
        prefix = prefix.decode("utf-8", errors="replace")
    refusal = sniff(prefix.removeprefix(_BOM))
    if refusal is not None:
        raise MocapFormatError(where, *refusal)


def first_lines(prefix: str, limit: int = 64):
    """The non-blank lines of a file's prefix as (1-based line, stripped text), at most
    ``limit`` (the sniffers read only their first words, which a cut-off last line keeps).

    Examples
    --------
    >>> list(first_lines("a\\n\\n b \\nc", limit=2))
    [(1, 'a'), (3, 'b')]
    """
    found = 0
    for number, line in enumerate(prefix.splitlines(), start=1):
        if line.strip():
            yield number, line.strip()
            found += 1
            if found >= limit:
                return


def read_text_source(source, name=None, sniff=None) -> tuple[str, str]:
    """The text of a path-or-text reader argument, and the name to use in error messages.

    Parameters
    ----------
    source : str, os.PathLike, bytes
        A path to a file; or the file's content as ``bytes`` or as a ``str`` that holds a
        newline (an upload, a test string).
    name : str or None
        The display name of content given as text (e.g. an uploaded file's name); errors then
        say ``'<upload NAME>'``. Ignored for paths, which are named by themselves.
    sniff : callable or None
        ``sniff(prefix) -> (line, reason) or None``: given the first :data:`SNIFF_BYTES` of the
        content (decoded, byte-order mark removed), the line and the reason it is not this
        format, or None. A file is refused on that reason after reading only its prefix, so junk
        costs no memory.

    Returns
    -------
    text : str
        The content, decoded as UTF-8 (undecodable bytes replaced), without a leading UTF-8
        byte-order mark (some Windows tools write one).
    where : str
        The path, ``'<upload NAME>'`` or ``'<text>'``.

    Raises
    ------
    MocapFormatError
        When the file cannot be read, is empty, holds binary data (NUL bytes) or fails ``sniff``.
    InputTypeError
        When ``source`` is neither a path, bytes nor text.

    Examples
    --------
    >>> read_text_source("a b\\n", name="x.bvh")
    ('a b\\n', '<upload x.bvh>')
    """
    if isinstance(source, (bytes, bytearray, memoryview)):
        data = bytes(source)
        where = f"<upload {name}>" if name else "<text>"
        _sniff(data[:SNIFF_BYTES], sniff, where)
    elif isinstance(source, str) and ("\n" in source or "\r" in source):
        data = None
        text = source.removeprefix(_BOM)
        where = f"<upload {name}>" if name else "<text>"
        _sniff(text[:SNIFF_BYTES], sniff, where)
    elif isinstance(source, (str, Path)) or hasattr(source, "__fspath__"):
        where = str(source)
        try:
            with open(source, "rb") as handle:
                _sniff(handle.read(SNIFF_BYTES), sniff, where)
                handle.seek(0)
                data = handle.read()
        except OSError as exc:
            raise MocapFormatError(where, None, f"cannot read the file: {exc.strerror or exc}") from exc
    else:
        raise InputTypeError(f"source must be a path, bytes or text, got {type(source).__name__}")
    if data is not None:
        if b"\x00" in data:
            raise MocapFormatError(where, None, "binary data (NUL bytes): not a text motion file")
        text = data.decode("utf-8", errors="replace").removeprefix(_BOM)
    if not text.strip():
        raise MocapFormatError(where, None, "the file is empty")
    return text, where
