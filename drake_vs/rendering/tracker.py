"""The dot tracker (docs/camera-realism.md): at each frame, the dots found in the rendered
image and kept in correspondence, as the camera's image points."""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem
from pydrake.systems.sensors import ImageRgba8U

from drake_vs.plant.projection import FrameNoise
from drake_vs.rendering.dots import (
    LOSS_KINDS,
    MIN_DOT_DIAMETER_PX,
    Loss,
    detect_blobs,
    match_dots,
)

# The status entries of the tracker's second discrete state group.
_FRAMES, _LOST_DOT, _LOST_KIND, _LOST_OTHER, _LOST_TIME = range(5)
_UNLOST = np.array([0.0, -1.0, 0.0, -1.0, 0.0])


class DotTracker(LeafSystem):
    """Tracks the target's N dots in the camera's colour image, once per frame.

    At the first frame each dot takes the blob nearest its position in the initial image
    (``prime``: what a user's click does in ViSP); at each later frame, the blob nearest
    its position predicted at constant velocity from the last two frames
    (drake_vs.rendering.dots.match_dots). The measurement, plus optional seeded Gaussian
    noise, is held for the frame and delayed by whole frames.

    Ports:

    - input ``color_image``: ImageRgba8U, rendered when the tracker reads it (at frames).
    - output ``image_points``: vector 2N, [u₁, v₁, …, u_N, v_N] px, the measurement of
      ``latency_frames`` frames ago.

    A lost dot (``lost``) freezes the tracker: its output keeps the last good measurement,
    and the run's monitor ends the run with ``features_lost``.
    """

    def __init__(self, *, count: int, frame_period_s: float, latency_frames: int = 0,
                 noise_std_px: float = 0.0, noise_seed: int = 0) -> None:
        super().__init__()
        self._count, self._period = count, frame_period_s
        self._frames = latency_frames + 1
        self._noise = FrameNoise(noise_std_px, noise_seed, 2 * count)
        self._image = self.DeclareAbstractInputPort("color_image",
                                                    AbstractValue.Make(ImageRgba8U()))
        # Group 0: the measurements of the last latency + 1 frames (oldest first), the
        # tracked centroids of this and the previous frame (2N each) and the areas (N).
        size = 2 * count * self._frames + 5 * count
        self._track = self.DeclareDiscreteState(size)
        # Group 1: frames seen, the lost dot (-1: none), how (index into LOSS_KINDS), the
        # dot it merged with and when.
        self._status = self.DeclareDiscreteState(_UNLOST)
        self.DeclarePeriodicDiscreteUpdateEvent(frame_period_s, 0.0, self._update)
        self.DeclareVectorOutputPort("image_points", 2 * count, self._calc_image_points,
                                     prerequisites_of_calc={self.xd_ticket()})

    def prime(self, context, image_points: np.ndarray, diameters_px: np.ndarray,
              image_size_px: tuple[float, float]) -> None:
        """Start a run: every dot at its initial image position (2N), nothing lost, unless
        a dot starts outside the image or too small to detect (its initial diameter below
        MIN_DOT_DIAMETER_PX)."""
        count, frames = self._count, self._frames
        track = np.concatenate([np.tile(image_points, frames + 2), np.zeros(count)])
        context.SetDiscreteState(self._track, track)
        status = _UNLOST.copy()
        uv = image_points.reshape(-1, 2)
        outside = np.flatnonzero(~np.all((uv >= 0.0) & (uv <= image_size_px), axis=1))
        small = np.flatnonzero(~(diameters_px >= MIN_DOT_DIAMETER_PX))
        if len(outside):
            status[[_LOST_DOT, _LOST_KIND]] = outside[0], LOSS_KINDS.index("outside")
        elif len(small):
            status[[_LOST_DOT, _LOST_KIND]] = small[0], LOSS_KINDS.index("too_small")
        context.SetDiscreteState(self._status, status)

    def lost(self, context) -> tuple[Loss, float] | None:
        """The dot lost in this run and the time of the frame that lost it, or None."""
        status = context.get_discrete_state(self._status).value()
        if status[_LOST_DOT] < 0:
            return None
        return (Loss(int(status[_LOST_DOT]), LOSS_KINDS[int(status[_LOST_KIND])],
                     int(status[_LOST_OTHER])), float(status[_LOST_TIME]))

    def _calc_image_points(self, context, output) -> None:
        output.SetFromVector(context.get_discrete_state(self._track).value()[:2 * self._count])

    def _update(self, context, discrete_state) -> None:
        status = context.get_discrete_state(self._status).value().copy()
        if status[_LOST_DOT] >= 0:
            return
        count, frames = self._count, self._frames
        track = context.get_discrete_state(self._track).value()
        current = track[2 * count * frames:][:2 * count].reshape(count, 2)
        previous = track[2 * count * (frames + 1):][:2 * count].reshape(count, 2)
        first = status[_FRAMES] == 0
        areas = None if first else track[-count:]
        predicted = current if first else 2 * current - previous
        blobs = detect_blobs(self._image.Eval(context).data)
        centroids, new_areas, loss = match_dots(predicted, areas, blobs)
        if loss is not None:
            status[[_LOST_DOT, _LOST_KIND, _LOST_OTHER, _LOST_TIME]] = (
                loss.dot, LOSS_KINDS.index(loss.kind), loss.other, context.get_time())
            discrete_state.set_value(self._status, status)
            return
        frame = round(context.get_time() / self._period)
        measured = centroids.reshape(-1) + self._noise(frame)
        history = np.concatenate([track[2 * count:2 * count * frames], measured])
        discrete_state.set_value(self._track, np.concatenate(
            [history, centroids.reshape(-1), current.reshape(-1), new_areas]))
        status[_FRAMES] += 1
        discrete_state.set_value(self._status, status)

