"""The walk: the LOA1 skeleton, the 13 walk attributes, the readable walk model and its fast twin.

* the attributes of Table 1 and the search vector (:class:`WalkAttributes`, :data:`VECTOR_NAMES`);
* the skeleton and forward kinematics (:class:`Skeleton`, :func:`forward_kinematics`);
* the paper's rules, one readable function each (:func:`walk_cycle`, :func:`frame_pose`,
  :func:`frame_phase`, :func:`ease`, ...: ``_walk_model.py``, read it beside the paper);
* the same walk, fast, for the searches (:func:`generate_cycle`, :func:`generate_positions`),
  checked equal to the readable model at every joint;
* the extensions past the paper (:class:`ModelSpec`, :data:`PAPER_MODEL`) and the attributes
  measured back on a walk (:func:`measure_key_frames`).
"""
from walkfit.walk._attributes import (
    ATTRIBUTES,
    DEFAULT_PHASE_FRAMES,
    NEIGHBOUR_STEPS,
    VECTOR_NAMES,
    PhaseFrames,
    WalkAttributes,
    bounds,
    default_attributes,
    validate_vector,
)
from walkfit.walk._bezier import ankle_path, ankle_path_control_points, cubic_bezier
from walkfit.walk._extensions import EXTENSION_BY_NAME, EXTENSIONS, KEPT_EXTENSIONS, PAPER_MODEL, ModelSpec
from walkfit.walk._generator import WalkCycle, generate_cycle, generate_positions, generate_root_relative
from walkfit.walk._measures import KeyFrameMeasures, measure_key_frames
from walkfit.walk._skeleton import (
    LOA1_JOINTS,
    LOA1_PARENTS,
    LimbLengths,
    Skeleton,
    default_skeleton,
    forward_kinematics,
    limb_lengths,
    loa1_skeleton,
)
from walkfit.walk._walk_model import (
    ARM_CENTRE_DEG,
    EASE_LIMITS,
    ELBOW_GAIN,
    ELBOW_REST_DEG,
    Extensions,
    ModelCycle,
    ankle_targets,
    arm_swing,
    ease,
    forearm_angle,
    frame_phase,
    frame_pose,
    hip_position,
    key_frame_hips,
    leg_ik,
    lift_off,
    mirrored_pose,
    pose_positions,
    reach_limits,
    rear_foot_roll,
    stance_reach,
    swing_control_points,
    upper_arm_angles,
    walk_cycle,
)

__all__ = [
    # Table 1's attributes and the search vector
    "ATTRIBUTES", "DEFAULT_PHASE_FRAMES", "NEIGHBOUR_STEPS", "VECTOR_NAMES", "PhaseFrames",
    "WalkAttributes", "bounds", "default_attributes", "validate_vector",
    # the skeleton
    "LOA1_JOINTS", "LOA1_PARENTS", "LimbLengths", "Skeleton", "default_skeleton",
    "forward_kinematics", "limb_lengths", "loa1_skeleton",
    # the readable walk model: the paper's rules
    "ARM_CENTRE_DEG", "EASE_LIMITS", "ELBOW_GAIN", "ELBOW_REST_DEG", "Extensions", "ModelCycle",
    "ankle_targets", "arm_swing", "ease", "forearm_angle", "frame_phase", "frame_pose",
    "hip_position", "key_frame_hips", "leg_ik", "lift_off", "mirrored_pose", "pose_positions",
    "reach_limits", "rear_foot_roll", "stance_reach",
    "swing_control_points", "upper_arm_angles", "walk_cycle",
    "ankle_path", "ankle_path_control_points", "cubic_bezier",
    # the fast generator
    "WalkCycle", "generate_cycle", "generate_positions", "generate_root_relative",
    # extensions and measures
    "EXTENSIONS", "EXTENSION_BY_NAME", "KEPT_EXTENSIONS", "PAPER_MODEL", "ModelSpec",
    "KeyFrameMeasures", "measure_key_frames",
]
