"""Every motion container counts its frames and its seconds with one definition
(:mod:`walkfit.walk._frames`), and the counts agree with its arrays and its frame rate."""
from __future__ import annotations

import inspect

import numpy as np
import pytest

from walkfit.directing import ManyStepWalk, walk_many_steps
from walkfit.mocap import Motion, ReferenceWalk, load_bvh, load_reference, synthetic_reference
from walkfit.mocap._samples import shipped_clip_folder
from walkfit.walk import (
    DEFAULT_PHASE_FRAMES,
    LimbLengths,
    ModelCycle,
    PhaseFrames,
    WalkCycle,
    default_attributes,
    generate_cycle,
    walk_cycle,
)
from walkfit.walk._frames import FrameCount, TimedFrames

#: Every motion container, and whether it has a frame rate.
CONTAINERS = {WalkCycle: True, ManyStepWalk: True, Motion: True, ReferenceWalk: True,
              ModelCycle: False}


def frames_of(container) -> int:
    """The frames of a container, counted on its positions."""
    positions = container.positions() if isinstance(container, Motion) else container.positions
    return np.shape(positions)[0]


def containers():
    clip = shipped_clip_folder() / "07_01.bvh"
    cycle = generate_cycle(default_attributes(), PhaseFrames(20, 8, 22), frame_rate=100.0)
    return {
        "WalkCycle": cycle,
        "ManyStepWalk": walk_many_steps(default_attributes(), DEFAULT_PHASE_FRAMES, cycles=3),
        "Motion": load_bvh(clip),
        "a clip's part": load_bvh(clip).frames(10, 47),
        "ReferenceWalk (synthetic)": synthetic_reference(seed=3),
        "ReferenceWalk (a clip)": load_reference(clip),
        "ModelCycle": walk_cycle(default_attributes(), PhaseFrames(20, 8, 22), LimbLengths.default()),
    }


@pytest.mark.parametrize("name", list(containers()))
def test_a_containers_frames_and_seconds_agree_with_its_positions_and_frame_rate(name):
    container = containers()[name]
    assert isinstance(container, FrameCount)
    assert container.n_frames == frames_of(container) > 0
    assert type(container.n_frames) is int
    if isinstance(container, TimedFrames):
        assert container.duration == pytest.approx(frames_of(container) / container.frame_rate,
                                                    rel=1e-15)


def test_the_many_step_walk_counts_every_cycle_and_a_reference_walks_motion_its_own_frames():
    walk = containers()["ManyStepWalk"]
    assert walk.n_frames == 3 * DEFAULT_PHASE_FRAMES.cycle_frames == 3 * walk.cycle_frames
    reference = containers()["ReferenceWalk (a clip)"]
    assert reference.motion.n_frames == reference.n_frames   # the display motion: the same cycle
    assert reference.motion.duration == reference.duration


@pytest.mark.parametrize("container", list(CONTAINERS), ids=lambda c: c.__name__)
def test_frames_and_seconds_are_defined_once_for_every_container(container):
    # the property objects are the ones of walkfit.walk._frames, and no container writes its own
    assert inspect.getattr_static(container, "n_frames") is vars(FrameCount)["n_frames"]
    defined_here = [cls.__name__ for cls in container.__mro__
                    if cls not in (FrameCount, TimedFrames)
                    and {"n_frames", "duration"} & set(vars(cls))]
    assert not defined_here, f"{container.__name__}: n_frames or duration written again in {defined_here}"
    if CONTAINERS[container]:
        assert inspect.getattr_static(container, "duration") is vars(TimedFrames)["duration"]
        assert "frame_rate" in {f for cls in container.__mro__
                                for f in getattr(cls, "__dataclass_fields__", {})}
    else:
        assert not hasattr(container, "duration")



def test_a_cut_cycle_counts_its_frames_from_its_bounds_and_takes_its_seconds_from_timed_frames():
    # a GaitCycle holds no positions: its frames are stop - start, its duration TimedFrames'
    from walkfit.mocap import GaitCycle

    assert inspect.getattr_static(GaitCycle, "duration") is vars(TimedFrames)["duration"]
    reference = containers()["ReferenceWalk (a clip)"]
    cycle = GaitCycle(start=10, stop=10 + reference.n_frames, key_frames={},
                      phase_frames=reference.phase_frames, steps={}, frame_rate=reference.frame_rate)
    assert cycle.n_frames == reference.n_frames and cycle.duration == reference.duration
