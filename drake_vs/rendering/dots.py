"""Finding the target's dots in a colour image and keeping each one's identity from frame to
frame (docs/camera-realism.md), as ViSP's vpDot2 does: dark blobs labelled by
``scipy.ndimage``, their centroids, and each dot matched to the blob nearest its predicted
position, or reported lost."""

import dataclasses as dc

import numpy as np
from scipy import ndimage
from scipy.optimize import linear_sum_assignment

# A pixel belongs to a dot when its red channel is below this (the dots are near black, the
# plate white, the background light blue).
DARK_THRESHOLD = 100
# A blob this many times its dot's area in the previous frame (plus MERGE_SLACK_PX px) is
# two dots merged.
MERGE_AREA_RATIO = 1.6
MERGE_SLACK_PX = 4.0
# The smallest dot, in pixels of area, that is detected at all.
MIN_DOT_AREA_PX = 4


@dc.dataclass(frozen=True)
class Blobs:
    """Dark blobs of one image: centroids (M×2, u, v px), areas (M,) px and whether each
    touches the image's border (M,)."""

    centroids: np.ndarray
    areas: np.ndarray
    on_border: np.ndarray


def detect_blobs(rgba: np.ndarray) -> Blobs:
    """The dark blobs of an H×W×(3|4) image of uint8, with sub-pixel centroids.

    Pixel (row r, column c) covers [c, c + 1] × [r, r + 1] in (u, v): its centre is
    (c + ½, r + ½), the convention of Drake's CameraInfo and of docs/conventions.md.
    Blobs smaller than MIN_DOT_AREA_PX are noise and left out.
    """
    mask = np.asarray(rgba)[..., 0] < DARK_THRESHOLD
    labels, _ = ndimage.label(mask)
    height, width = mask.shape
    centroids, areas, on_border = [], [], []
    # Each blob's statistics from its bounding box alone: the image is large, the blobs small.
    for number, (rows, columns) in enumerate(ndimage.find_objects(labels), start=1):
        row, column = np.nonzero(labels[rows, columns] == number)
        if len(row) < MIN_DOT_AREA_PX:
            continue
        centroids.append((column.mean() + columns.start + 0.5, row.mean() + rows.start + 0.5))
        areas.append(len(row))
        on_border.append(rows.start == 0 or columns.start == 0 or rows.stop == height
                         or columns.stop == width)
    if not centroids:
        return Blobs(np.zeros((0, 2)), np.zeros(0), np.zeros(0, dtype=bool))
    return Blobs(np.array(centroids), np.array(areas, dtype=float), np.array(on_border))


LOSS_KINDS = ("hidden", "left_image", "merged", "too_small", "outside")
# The smallest dot diameter, px, that the first image may show.
MIN_DOT_DIAMETER_PX = 3.0


@dc.dataclass(frozen=True)
class Loss:
    """Why dot ``dot`` was lost: ``kind`` one of LOSS_KINDS; ``other`` the dot it merged
    with (-1 if none is known)."""

    dot: int
    kind: str
    other: int = -1

    def describe(self) -> str:
        """In words, e.g. "dot 4 left the image"."""
        if self.kind == "merged":
            return (f"dot {self.dot} merged with dot {self.other}" if self.other >= 0
                    else f"dot {self.dot} merged with another blob")
        if self.kind == "too_small":
            return (f"dot {self.dot} is too small to detect in the first image (less than "
                    f"{MIN_DOT_DIAMETER_PX:g} px across; a larger sensor.dot_radius_m helps)")
        if self.kind == "outside":
            return f"dot {self.dot} is outside the image at the start"
        if self.kind == "left_image":
            return f"dot {self.dot} left the image"
        return f"dot {self.dot} is hidden or was not found near where it was expected"


def gate_px(predicted: np.ndarray) -> float:
    """How far from its prediction a dot's blob may be: half the smallest distance between two
    predicted dots, so that no blob is within reach of two dots."""
    differences = predicted[:, None, :] - predicted[None, :, :]
    distances = np.linalg.norm(differences, axis=2)
    distances[np.diag_indices(len(predicted))] = np.inf
    return 0.5 * float(distances.min()) if len(predicted) > 1 else np.inf


def match_dots(predicted: np.ndarray, areas: np.ndarray | None, blobs: Blobs
               ) -> tuple[np.ndarray, np.ndarray, Loss | None]:
    """Each dot's blob: (centroids N×2, areas N, None), or the first dot lost.

    Args:
        predicted: N×2 px, where each dot is expected in this image.
        areas: N px, each dot's area in the previous image (None at the first image).
        blobs: the image's blobs.

    A dot is lost when no blob lies within ``gate_px`` of its prediction (hidden, or gone),
    when its blob touches the image's border (leaving it: the centroid is cut), or when its
    blob is another dot's too or far larger than the dot was (merged). A lost dot is never
    given another's blob: the match is one to one, and within the gate.
    """
    count = len(predicted)
    gate = gate_px(predicted)
    if len(blobs.centroids) == 0:
        return predicted, np.zeros(count), Loss(0, "hidden")
    distance = np.linalg.norm(predicted[:, None, :] - blobs.centroids[None, :, :], axis=2)
    rows, columns = linear_sum_assignment(np.minimum(distance, 1e6))
    blob_of = np.full(count, -1)
    blob_of[rows] = columns
    for dot in range(count):
        nearest = int(np.argmin(distance[dot]))
        if distance[dot, nearest] > gate:
            return predicted, np.zeros(count), Loss(dot, "hidden")
        if blob_of[dot] != nearest:  # its nearest blob went to another dot
            other = int(np.flatnonzero(blob_of == nearest)[0])
            return predicted, np.zeros(count), Loss(dot, "merged", other)
        if blobs.on_border[nearest]:
            return predicted, np.zeros(count), Loss(dot, "left_image")
        if areas is not None and blobs.areas[nearest] > (MERGE_AREA_RATIO * areas[dot]
                                                         + MERGE_SLACK_PX):
            others = np.flatnonzero(np.linalg.norm(predicted - blobs.centroids[nearest], axis=1)
                                    < np.sqrt(blobs.areas[nearest]))
            other = next((int(i) for i in others if i != dot), -1)
            return predicted, np.zeros(count), Loss(dot, "merged", other)
    return blobs.centroids[blob_of], blobs.areas[blob_of], None
