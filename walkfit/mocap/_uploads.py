"""Uploaded clips: which files make one clip, and the reference walk of their bytes.

An upload is one ``.bvh`` file, or one ``.amc`` file with one ``.asf`` (its skeleton), each at
most :data:`MAX_UPLOAD_MB`. :func:`classify_upload` checks that and sorts the files;
:func:`reference_from_upload` reads them. The app's uploader calls both (through a cache); they
raise :class:`~walkfit.errors.MocapFormatError` naming the file for any bad upload.

Examples
--------
>>> classify_upload([("07.ASF", b"skeleton"), ("07_05.amc", b"motion")])
('07_05.amc', b'motion', '07.ASF', b'skeleton')
>>> classify_upload([("walk.txt", b"hello")])
Traceback (most recent call last):
...
walkfit.errors.MocapFormatError: walk.txt: wrong format: expected a .bvh file, or an .asf and an
.amc file; got .txt
"""
from __future__ import annotations

import warnings
from collections.abc import Sequence
from pathlib import Path

from walkfit.errors import MocapFormatError, WalkfitWarning
from walkfit.mocap._reference import ReferenceWalk

#: Largest accepted upload, megabytes (the app's file uploader has the same limit).
MAX_UPLOAD_MB = 20
#: File types an upload may hold.
UPLOAD_TYPES = ("bvh", "asf", "amc")


def classify_upload(files: Sequence[tuple[str, bytes]]):
    """Check an upload and sort it into (name, data, asf_name, asf_data).

    Parameters
    ----------
    files : sequence of (str, bytes)
        File name and content of each uploaded file: one ``.bvh``, or one ``.amc`` and one ``.asf``.

    Returns
    -------
    tuple
        ``(name, data, asf_name, asf_data)``; the ASF entries are None for a BVH.

    Raises
    ------
    walkfit.errors.MocapFormatError
        Naming the file: too large, an unknown extension, or a combination that is not one clip.
    """
    if not files:
        raise MocapFormatError("<upload>", None, "no file was uploaded")
    by_kind: dict[str, list[tuple[str, bytes]]] = {kind: [] for kind in UPLOAD_TYPES}
    for name, data in files:
        size_mb = len(data) / 1e6
        if size_mb > MAX_UPLOAD_MB:
            raise MocapFormatError(name, None, f"the file is {size_mb:.1f} MB; uploads are limited to "
                                               f"{MAX_UPLOAD_MB} MB")
        kind = Path(name).suffix.lower().lstrip(".")
        if kind not in by_kind:
            raise MocapFormatError(name, None, f"wrong format: expected a .bvh file, or an .asf and "
                                               f"an .amc file; got .{kind or '(no extension)'}")
        by_kind[kind].append((name, bytes(data)))
    counts = {k: len(v) for k, v in by_kind.items()}
    if counts == {"bvh": 1, "asf": 0, "amc": 0}:
        (name, data), = by_kind["bvh"]
        return name, data, None, None
    if counts == {"bvh": 0, "asf": 1, "amc": 1}:
        (name, data), = by_kind["amc"]
        (asf_name, asf_data), = by_kind["asf"]
        return name, data, asf_name, asf_data
    names = ", ".join(name for name, _ in files)
    if counts["amc"] == 1 and counts["asf"] == 0 and counts["bvh"] == 0:
        raise MocapFormatError(names, None, "an AMC file needs its ASF skeleton: upload both together")
    raise MocapFormatError(names, None, "upload one clip: a single .bvh file, or one .asf with one .amc")


def reference_from_upload(name: str, data: bytes, asf_name: str | None = None,
                          asf_data: bytes | None = None) -> ReferenceWalk:
    """The reference walk of uploaded bytes: a BVH file, or an AMC file with its ASF.

    Parameters
    ----------
    name : str
        The uploaded file's name (``.bvh`` or ``.amc``); error messages name it.
    data : bytes
        Its content.
    asf_name, asf_data : str and bytes, optional
        The ASF skeleton, required for an AMC file.

    Returns
    -------
    ReferenceWalk
        Named after the file's stem, ``source`` ``'upload:<name>'``.

    Raises
    ------
    walkfit.errors.WalkfitError
        The reader's error (naming the upload and line) or a gait-detection error.
    """
    from walkfit.mocap import load_motion, read_asf, reference_from_motion

    asf = None if asf_data is None else read_asf(asf_data, name=asf_name)  # its errors name the ASF
    motion = load_motion(data, asf=asf, name=name)
    return reference_from_motion(motion, Path(name).stem, source=f"upload:{name}")


def upload_warnings(name: str, asf_name: str | None = None) -> list[str]:
    """What is suspicious about an accepted upload, as messages for the app to show.

    Reading an upload is cached, and a cache hit replays no warning, so the app asks here: an
    AMC with another subject's ASF (:func:`walkfit.mocap._plausibility.warn_if_other_subject`).

    Examples
    --------
    >>> upload_warnings("08_01.amc", "07.asf")[0].split(":")[0]
    "08_01.amc is a trial of subject 8 but its skeleton 07.asf is subject 7's"
    >>> upload_warnings("07_05.amc", "07.asf"), upload_warnings("07_01.bvh")
    ([], [])
    """
    from walkfit.mocap._plausibility import warn_if_other_subject

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", WalkfitWarning)
        if asf_name is not None:
            warn_if_other_subject(name, asf_name)
    return [str(w.message) for w in caught if issubclass(w.category, WalkfitWarning)]
