"""Motion capture: read BVH and ASF/AMC clips, normalise, retarget to LOA1, find gait key frames,
cut one cycle into a :class:`~walkfit.reference.ReferenceWalk`, export BVH; the CMU catalogue.

The usual entry points are :func:`load_reference` (a file to a reference walk) and
:func:`load_motion` / :func:`reference_from_motion` (the two halves).
"""
from walkfit.mocap import cmu
from walkfit.mocap.asf_amc import AsfSkeleton, read_amc, read_asf
from walkfit.mocap.bvh import read_bvh, reference_frame_count
from walkfit.mocap.cmu import (
                               CmuIndex,
                               LocalClip,
                               TrialFiles,
                               TrialId,
                               cached_trial,
                               default_cache_dir,
                               download_trial,
                               find_asf,
                               list_local_clips,
                               load_index,
                               mocap_dir,
                               parse_trial_id,
                               read_index,
                               trial_urls,
)
from walkfit.mocap.export import bvh_text, write_bvh
from walkfit.mocap.heading import normalise_heading, walking_direction
from walkfit.mocap.keyframes import (
                               CYCLE_KEYS,
                               GaitCycle,
                               GaitEvents,
                               cut_cycle,
                               cycle_from_key_frames,
                               detect_gait_events,
                               measure_gait,
)
from walkfit.mocap.loading import load_motion, load_reference, reference_from_motion
from walkfit.mocap.motion import Motion
from walkfit.mocap.retarget import (
                               CORRESPONDENCE,
                               Retargeted,
                               find_correspondence,
                               loa1_positions,
                               measure_limbs,
                               retarget_to_loa1,
                               toe_tip_positions,
)

__all__ = [
    "Motion", "read_bvh", "reference_frame_count", "AsfSkeleton", "read_asf", "read_amc",
    "load_motion", "find_asf", "normalise_heading", "walking_direction",
    "CORRESPONDENCE", "find_correspondence", "loa1_positions", "measure_limbs",
    "retarget_to_loa1", "Retargeted", "toe_tip_positions", "detect_gait_events", "measure_gait",
    "cut_cycle", "cycle_from_key_frames", "GaitEvents", "GaitCycle", "CYCLE_KEYS",
    "reference_from_motion", "load_reference", "write_bvh", "bvh_text", "cmu", "CmuIndex",
    "LocalClip", "TrialFiles", "TrialId", "cached_trial", "default_cache_dir", "download_trial",
    "list_local_clips", "load_index", "mocap_dir", "parse_trial_id", "read_index", "trial_urls",
]
