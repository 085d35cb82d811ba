"""The Meshcat replay: self-contained, animated, the logged path; and, where Chromium is
installed, rendered in a real browser (the arm's drawing: test_replay_arm.py)."""

import json
import re
import shutil
import subprocess
import sys
from html.parser import HTMLParser

import matplotlib.image
import numpy as np
import pytest
from support.meshcat_html import commands

from drake_vs import run_task
from drake_vs.presentation.replay import TARGET_COLOUR, replay_html, write_replay
from drake_vs.presentation.replay_view import MEASURED_COLOUR
from drake_vs.presentation.style import hex_rgb, law_rgb

LAWS = ("pbvs", "ibvs", "2.5d")


@pytest.fixture(scope="module")
def runs():
    return [run_task(law, "general-motion", 50.0) for law in LAWS]


@pytest.fixture(scope="module")
def html(runs):
    return replay_html(runs)


class _Resources(HTMLParser):
    """Every src and href attribute of the page's elements (not of its scripts' text)."""

    def __init__(self):
        super().__init__()
        self.references = []

    def handle_starttag(self, tag, attrs):
        self.references += [value for name, value in attrs if name in ("src", "href")]


def test_html_is_self_contained(html):
    parser = _Resources()
    parser.feed(html)
    assert not [r for r in parser.references if r and not r.startswith(("data:", "#"))]
    assert not re.search(r'fetch\("(?!data:)', html)  # every embedded command is inline
    assert 'id="drake-vs-legend"' in html


def test_paths_are_the_logged_paths_and_the_cameras_are_animated(html, runs):
    found = commands(html)
    animation = next(c for c in found if c["type"] == "set_animation")
    animated = {a["path"]: a["clip"]["tracks"] for a in animation["animations"]}
    for index, result in enumerate(runs):
        root = f"/laws/{index}_{result.scenario.method}"
        path = next(c for c in found if c.get("path") == f"{root}/path")
        position = path["object"]["geometries"][0]["data"]["attributes"]["position"]
        vertices = np.frombuffer(position["array"][1], dtype=np.float32).reshape(-1, 3)
        np.testing.assert_allclose(vertices, result.p_WC, rtol=1e-6, atol=1e-6)
        tracks = {t["name"]: t["keys"] for t in animated[f"{root}/camera"]}
        np.testing.assert_allclose(tracks[".position"][0]["value"], result.p_WC[0], atol=1e-9)
        np.testing.assert_allclose(tracks[".position"][-1]["value"], result.p_WC[-1],
                                   atol=1e-9)


def test_written_atomically(runs, tmp_path):
    path = write_replay(tmp_path / "replay.html", runs[:1])
    text = path.read_text()
    assert "<html" in text[:1000] and text.rstrip().endswith("</html>")
    assert not list(tmp_path.glob(".*"))
    with pytest.raises(ValueError):
        write_replay(tmp_path / "empty.html", [])
    assert not (tmp_path / "empty.html").exists()


def test_replay_command_errors():
    bad = subprocess.run([sys.executable, "-m", "drake_vs.cli", "replay", "--method", "magic",
                          "--task", "general-motion", "--amount", "10", "--html", "x.html"],
                         capture_output=True, text=True, timeout=600, check=False)
    assert bad.returncode == 2 and len(bad.stderr.strip().splitlines()) == 1


CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


@pytest.mark.skipif(CHROMIUM is None, reason="Chromium is not installed (./test.sh installs it)")
def test_replay_renders_in_a_browser(html, tmp_path):
    page, shot = tmp_path / "replay.html", tmp_path / "shot.png"
    page.write_text(html)
    subprocess.run([CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu",
                    "--enable-unsafe-swiftshader", "--use-angle=swiftshader",
                    "--disable-background-networking", "--disable-component-update",
                    "--disable-sync", "--no-first-run", f"--user-data-dir={tmp_path / 'u'}",
                    "--window-size=800,600", "--virtual-time-budget=5000",
                    f"--screenshot={shot}", page.as_uri()],
                   capture_output=True, timeout=600, check=False)
    image = matplotlib.image.imread(shot)[..., :3]
    assert image.std() > 0.02  # not a blank page

    def pixels_of(rgb):
        return np.argwhere(np.all(np.abs(image - np.array(rgb)) < 0.12, axis=2))

    legend_width = 200  # the legend's swatches sit in the top-left corner
    target = pixels_of(TARGET_COLOUR)
    assert len(target[target[:, 1] > legend_width]) > 5
    centres = []
    for law in LAWS:
        found = pixels_of(law_rgb(law))
        found = found[(found[:, 1] > legend_width) | (found[:, 0] > 120)]
        assert len(found) > 10, law
        centres.append(found[:, 1].mean())
    # Side by side, left to right in the order given.
    assert centres == sorted(centres)
    # The camera views' panel, bottom right: each run's measured points.
    assert len(pixels_of(hex_rgb(MEASURED_COLOUR))) > 3 * len(LAWS)


def test_the_camera_view_panel_follows_the_measured_points(runs, html):
    panel = json.loads(re.search(r"const runs = (\[.*?\]);\n", html).group(1))
    times = np.arange(len(panel[0])) / 30
    for run, frames in zip(runs, panel, strict=True):
        assert len(frames) == len(panel[0])
        for frame, time_s in zip(frames, times, strict=True):
            if np.any(np.isclose(run.t, time_s, rtol=0.0, atol=1e-6)):
                continue  # at a logged step's end the measurement changes: either is right
            i = int(np.searchsorted(run.t, time_s)) - 1  # the last logged sample before
            assert np.array(frame, dtype=float) == pytest.approx(
                run.measured_image_points[i].reshape(-1, 2), abs=0.01)
    # Drawn at the first frame before any script runs.
    u, v = runs[0].measured_image_points[0, :2]
    assert f'id="drake-vs-view-0-0" cx="{u:.1f}" cy="{v:.1f}"' in html
