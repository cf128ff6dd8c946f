"""What every motion container shares: its frames, its frame rate and its length in seconds.

A motion container (a generated :class:`~walkfit.walk.WalkCycle`, the readable model's
:class:`~walkfit.walk.ModelCycle`, a :class:`~walkfit.mocap.Motion`, a
:class:`~walkfit.mocap.ReferenceWalk`, a :class:`~walkfit.directing.ManyStepWalk`) holds
arrays whose first axis is the frame. :class:`FrameCount` counts those frames and
:class:`TimedFrames` adds the frame rate and the duration: each is defined here once, and the
containers inherit them.
"""
from __future__ import annotations

__all__ = ["FrameCount", "TimedFrames"]


class FrameCount:
    """A container of frames: ``n_frames`` is the length of the first axis of its frame array.

    A subclass names its frame array in ``_frame_array`` (default ``'positions'``, shape
    (F, J, 3); a :class:`~walkfit.mocap.Motion` counts its ``root_positions``, shape (F, 3)).

    Examples
    --------
    >>> import numpy as np
    >>> class Clip(FrameCount):
    ...     positions = np.zeros((5, 21, 3))
    >>> Clip().n_frames
    5
    """

    __slots__ = ()
    #: The attribute whose first axis is the frame.
    _frame_array = "positions"

    @property
    def n_frames(self) -> int:
        """Number of frames F."""
        return int(getattr(self, self._frame_array).shape[0])


class TimedFrames(FrameCount):
    """Frames at a frame rate: ``frame_rate`` (frames per second, a field of the container) and
    ``duration = n_frames / frame_rate`` seconds.

    Examples
    --------
    >>> import numpy as np
    >>> class Clip(TimedFrames):
    ...     positions, frame_rate = np.zeros((60, 21, 3)), 120.0
    >>> Clip().n_frames, Clip().duration
    (60, 0.5)
    """

    __slots__ = ()
    #: Frames per second; each container holds it as a field.
    frame_rate: float

    @property
    def duration(self) -> float:
        """``n_frames / frame_rate`` in seconds."""
        return self.n_frames / self.frame_rate
