"""Motion capture: read and write BVH and ASF/AMC clips, check that they are a real walk, retarget
them to LOA1, find the gait's key frames and cut one cycle into a :class:`ReferenceWalk`; find
clips in folders, the CMU database and the shipped samples.

The usual entry points are :func:`load_reference` (a file to a reference walk),
:func:`load_motion` / :func:`reference_from_motion` (the two halves) and :func:`resolve_clip`
(a clip's name, ``"07_01"`` or ``"synthetic"``, to a reference walk). Each file format has one
module and a symmetric pair, ``load_*`` / ``save_*`` (:func:`load_bvh` / :func:`save_bvh`,
:func:`load_asf_amc` / :func:`save_asf_amc`); :func:`load_motion` / :func:`save_motion` choose
the format by the file's extension.
"""
from walkfit.mocap._asf_amc import CMU_FRAME_RATE, AsfSkeleton, load_asf_amc, read_asf, save_asf_amc
from walkfit.mocap._bvh import load_bvh, reference_frame_count, save_bvh
from walkfit.mocap._clips import (
    SHARED_CLIP_FOLDER,
    ClipLocation,
    default_clip_folders,
    load_clip,
    locate_clip,
    resolve_clip,
    resolve_clips,
)
from walkfit.mocap._cmu import (
    DEFAULT_STYLES,
    STYLE_OF_TRIAL,
    WALKING_TRIALS,
    download_trial,
    list_local_clips,
)
from walkfit.mocap._heading import normalise_heading, walking_direction
from walkfit.mocap._keyframes import (
    CYCLE_KEYS,
    GaitCycle,
    GaitEvents,
    cut_cycle,
    cycle_from_key_frames,
    detect_gait_events,
    foot_curves,
    measure_gait,
)
from walkfit.mocap._loading import load_motion, load_reference, reference_from_motion, save_motion
from walkfit.mocap._motion import Motion
from walkfit.mocap._plausibility import HUMAN_RANGES, foot_contact, plausibility_measures
from walkfit.mocap._reference import ReferenceWalk
from walkfit.mocap._retarget import (
    CORRESPONDENCE,
    Retargeted,
    find_correspondence,
    loa1_positions,
    measure_limbs,
    retarget_to_loa1,
    toe_tip_positions,
)
from walkfit.mocap._samples import DEFAULT_CLIP, SHIPPED_CLIPS, fetch_samples, sample_folder
from walkfit.mocap._swing import LEGS, SwingComparison, compare_swings
from walkfit.mocap._synthetic import random_hidden_vector, synthetic_reference
from walkfit.mocap._uploads import (
    MAX_UPLOAD_MB,
    UPLOAD_TYPES,
    classify_upload,
    reference_from_upload,
    upload_warnings,
)

__all__ = [
    "MAX_UPLOAD_MB", "UPLOAD_TYPES", "upload_warnings",
    # the motion container and its files
    "Motion", "load_bvh", "save_bvh", "reference_frame_count", "AsfSkeleton", "read_asf",
    "load_asf_amc", "save_asf_amc", "CMU_FRAME_RATE", "load_motion", "save_motion",
    # a motion to a reference walk
    "normalise_heading", "walking_direction", "CORRESPONDENCE", "Retargeted", "find_correspondence",
    "loa1_positions", "measure_limbs", "retarget_to_loa1", "toe_tip_positions", "CYCLE_KEYS",
    "GaitCycle", "GaitEvents", "cut_cycle", "cycle_from_key_frames", "detect_gait_events",
    "foot_curves", "measure_gait", "reference_from_motion", "load_reference", "ReferenceWalk",
    # is it a real walk
    "HUMAN_RANGES", "foot_contact", "plausibility_measures",
    # clips by name: folders, CMU, the shipped samples, uploads, a synthetic walk
    "SHARED_CLIP_FOLDER", "ClipLocation", "default_clip_folders", "load_clip", "locate_clip",
    "resolve_clip", "resolve_clips", "DEFAULT_STYLES", "STYLE_OF_TRIAL", "WALKING_TRIALS",
    "download_trial", "list_local_clips", "DEFAULT_CLIP", "SHIPPED_CLIPS", "fetch_samples",
    "sample_folder", "classify_upload", "reference_from_upload", "random_hidden_vector",
    "synthetic_reference",
    # the swing curves over a recorded ankle's path
    "LEGS", "SwingComparison", "compare_swings",
]
