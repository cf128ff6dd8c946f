"""The data behind ``ARM_CENTRE_DEG``: real walkers swing their arms further back than forward."""
from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

from conftest import converted_files
from walkfit.walk import ARM_CENTRE_DEG

SCRIPT = Path(__file__).resolve().parents[1] / "scripts" / "arm_swing.py"


def _arm_table():
    spec = importlib.util.spec_from_file_location("arm_swing", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.arm_table


@pytest.mark.data
def test_arm_centre_is_the_median_of_the_walking_clips(cmu_dir):
    table = _arm_table()(cmu_dir)
    per_clip = table.groupby("clip")["mean"].mean()
    assert len(per_clip) >= 4, f"too few walking clips in {cmu_dir}: {list(per_clip.index)}"
    assert (per_clip < 0).all(), per_clip.to_dict()       # every walker's arms hang back on average
    if converted_files():
        # offline: the four shipped walkers of the eight the constant is the median of
        assert per_clip.min() < ARM_CENTRE_DEG < per_clip.max()
    else:
        assert ARM_CENTRE_DEG == pytest.approx(per_clip.median(), abs=0.5)
    # the mean and the midpoint of the swing agree to a few degrees, so centring the model's
    # (symmetric, eased) swing on the mean is a fair reading of the data
    assert (table["midpoint"] - table["mean"]).abs().max() < 3.0
