"""Shape checks of a fixed rank go through :func:`walkfit._validation.check_array`, whose
messages name the parameter, the expected shape and the shape given."""
from __future__ import annotations

import numpy as np
import pytest

from walkfit.errors import InputError, InputTypeError
from walkfit.mocap import Motion, loa1_positions, load_bvh, measure_limbs
from walkfit.mocap._retarget import kabsch
from walkfit.mocap._samples import shipped_clip_folder
from walkfit.walk import Skeleton, ankle_path


def test_a_motion_of_the_wrong_shape_is_refused_by_name_and_expected_shape():
    sk = Skeleton(("root", "tip"), np.array([-1, 0]), np.array([[0, 0, 0], [0, 1.0, 0]]))
    eye = np.tile(np.eye(3), (4, 2, 1, 1))
    with pytest.raises(InputError, match=r"root_positions must have shape \(F, 3\), got \(4, 2\)"):
        Motion(sk, np.zeros((4, 2)), eye, 120.0)
    with pytest.raises(InputError,
                       match=r"local_rotations must have shape \(4, 2, 3, 3\), got \(3, 2, 3, 3\)"):
        Motion(sk, np.zeros((4, 3)), eye[:3], 120.0)
    with pytest.raises(InputError, match=r"translations must have shape \(4, 2, 3\), got \(4, 3\)"):
        Motion(sk, np.zeros((4, 3)), eye, 120.0, translations=np.zeros((4, 3)))
    with pytest.raises(InputTypeError, match="root_positions must be an array of numbers"):
        Motion(sk, [["a", "b", "c"]] * 4, eye, 120.0)
    nan = np.zeros((4, 3))
    nan[1, 1] = np.nan      # a gap in a recording is the plausibility checks' to name, not the type's
    assert np.isnan(Motion(sk, nan, eye, 120.0).root_positions[1, 1])


def test_retargetings_arrays_of_the_wrong_shape_are_refused_by_name_and_expected_shape():
    with pytest.raises(InputError, match=r"targets must have shape \(F, 21, 3\), got \(5, 20, 3\)"):
        measure_limbs(np.zeros((5, 20, 3)))
    with pytest.raises(InputError, match=r"rest must have shape \(C, 3\), got \(4, 2\)"):
        kabsch(np.zeros((4, 2)), np.zeros((4, 2)))
    with pytest.raises(InputError, match=r"target must have shape \(\.\.\., 4, 3\) as rest has 4 points"):
        kabsch(np.zeros((4, 3)), np.zeros((7, 3, 3)))
    motion = load_bvh(shipped_clip_folder() / "07_01.bvh").frames(0, 5)
    with pytest.raises(InputError, match=rf"positions must have shape \(5, {motion.skeleton.n_joints}, 3\)"):
        loa1_positions(motion, np.zeros((4, motion.skeleton.n_joints, 3)))


def test_shape_checks_of_a_fixed_rank_are_check_arrays():
    """A hand-written ``must have shape`` is left only where check_array cannot say it: shapes with
    any number of leading axes (``(..., 3)``), and what is beyond a shape (``F >= 1``)."""
    import re
    from pathlib import Path

    root = Path(__file__).resolve().parents[1] / "walkfit"
    files = [*(root / "mocap").glob("*.py"), *(root / "directing").glob("*.py"),
             *(root / "walk" / name for name in ("_skeleton.py", "_measures.py", "_bezier.py")),
             root / "plotting" / "_scene3d.py"]
    by_hand = [f"{path.name}:{n}: {line.strip()}" for path in files
               for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), start=1)
               if re.search(r"must have shape", line) and "..." not in line and "F >= 1" not in line
               and "check_array" not in line and not line.strip().startswith((">>>", "#"))]
    assert not by_hand, "shape checks written by hand:\n" + "\n".join(by_hand)


def test_ankle_path_names_the_point_of_the_wrong_shape():
    points = [[0, 0], [1, 1], [2, 0], [0, 0], [0, 0], [0, 0], [0, 0]]
    assert ankle_path(*points, n=3).shape == (5, 2)
    points[4] = [0, 0, 0]
    with pytest.raises(InputError, match=r"ankle_path: peak1_cp must have shape \(2,\), got \(3,\)"):
        ankle_path(*points, n=3)
