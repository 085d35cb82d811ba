"""Dot detection and tracking (drake_vs.rendering.dots) on images drawn here, whose blobs'
centroids are known in closed form."""

import numpy as np
import pytest

from drake_vs.rendering.dots import (
    MIN_DOT_AREA_PX,
    detect_blobs,
    gate_px,
    match_dots,
)


def image_with_discs(centres: list[tuple[float, float]], radius: float,
                     size: tuple[int, int] = (200, 160)) -> np.ndarray:
    """A white RGBA image with black discs, pixel (r, c) black when its centre
    (c + ½, r + ½) lies inside a disc."""
    width, height = size
    v, u = np.mgrid[0:height, 0:width] + 0.5
    image = np.full((height, width, 4), 255, dtype=np.uint8)
    for cu, cv in centres:
        image[(u - cu) ** 2 + (v - cv) ** 2 <= radius ** 2, :3] = 0
    return image


def test_centroids_of_discs_are_their_centres_to_a_tenth_of_a_pixel():
    centres = [(40.3, 50.7), (120.25, 30.5), (90.0, 110.9)]
    blobs = detect_blobs(image_with_discs(centres, 8.0))
    order = np.argsort(blobs.centroids[:, 0])
    assert blobs.centroids[order] == pytest.approx(np.array(sorted(centres)), abs=0.1)
    assert blobs.areas == pytest.approx(np.pi * 64, rel=0.05)
    assert not blobs.on_border.any()


def test_the_pixel_centre_convention_a_single_pixel():
    image = np.full((10, 10, 4), 255, dtype=np.uint8)
    image[3:5, 6:8, :3] = 0  # rows 3-4, columns 6-7: the square [6, 8] × [3, 5]
    assert detect_blobs(image).centroids.tolist() == [[7.0, 4.0]]


def test_specks_and_the_border():
    image = image_with_discs([(5.0, 40.0), (100.0, 80.0)], 6.0)
    image[20, 150, :3] = 0  # one dark pixel: below MIN_DOT_AREA_PX
    assert MIN_DOT_AREA_PX > 1
    blobs = detect_blobs(image)
    assert len(blobs.centroids) == 2
    assert blobs.on_border[np.argmin(blobs.centroids[:, 0])]
    assert not blobs.on_border[np.argmax(blobs.centroids[:, 0])]


PREDICTED = np.array([[40.0, 50.0], [120.0, 30.0], [90.0, 110.0]])


def test_each_dot_takes_the_blob_nearest_its_prediction_whatever_the_blob_order():
    moved = PREDICTED + np.array([[2.0, -1.0], [-3.0, 2.0], [1.0, 1.0]])
    blobs = detect_blobs(image_with_discs([tuple(p) for p in moved[::-1]], 6.0))
    centroids, areas, loss = match_dots(PREDICTED, None, blobs)
    assert loss is None
    assert centroids == pytest.approx(moved, abs=0.1)
    assert np.all(areas > 50)


def test_a_missing_dot_is_hidden_and_no_other_blob_is_taken_for_it():
    blobs = detect_blobs(image_with_discs([tuple(PREDICTED[0]), tuple(PREDICTED[2])], 6.0))
    loss = match_dots(PREDICTED, None, blobs)[2]
    assert (loss.dot, loss.kind) == (1, "hidden")
    assert "dot 1" in loss.describe()


def test_a_wrong_correspondence_is_refused():
    # Dot 1's blob is gone and another blob sits between dots 0 and 1, nearer dot 0 than the
    # gate allows dot 1 to reach: the tracker must not hand it to dot 1.
    gate = gate_px(PREDICTED)
    stray = PREDICTED[0] + (PREDICTED[1] - PREDICTED[0]) * 0.3
    assert np.linalg.norm(stray - PREDICTED[1]) > gate
    blobs = detect_blobs(image_with_discs([tuple(PREDICTED[0]), tuple(stray),
                                           tuple(PREDICTED[2])], 6.0))
    loss = match_dots(PREDICTED, None, blobs)[2]
    assert loss is not None and loss.dot == 1


def test_two_dots_in_one_blob_are_merged():
    close = np.array([[60.0, 60.0], [76.0, 60.0], [150.0, 120.0]])
    previous_areas = np.full(3, np.pi * 36)
    blobs = detect_blobs(image_with_discs([(64.0, 60.0), (72.0, 60.0), (150.0, 120.0)], 6.0))
    assert len(blobs.centroids) == 2
    loss = match_dots(close, previous_areas, blobs)[2]
    assert loss.kind == "merged" and {loss.dot, loss.other} == {0, 1}


def test_a_dot_on_the_border_has_left_the_image():
    predicted = np.array([[4.0, 40.0], [100.0, 80.0]])
    blobs = detect_blobs(image_with_discs([(4.0, 40.0), (100.0, 80.0)], 6.0))
    loss = match_dots(predicted, None, blobs)[2]
    assert (loss.dot, loss.kind) == (0, "left_image")
