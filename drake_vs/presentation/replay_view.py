"""The camera's view beside a replay's 3-D scene: for each run, its image — the border, the
goal image and the points the camera measured — as an SVG panel that follows the replay's
animation time (Meshcat's ``viewer.animator.time``)."""

import html
import json

import numpy as np

from drake_vs.presentation.style import law_name
from drake_vs.simulation.simulate import RunResult

PANEL_WIDTH_PX = 130
# Neither is a law's colour (drake_vs.presentation.style), which marks the 3-D scenes.
GOAL_COLOUR, MEASURED_COLOUR = "#000000", "#ff00ff"


def sample_at(result: RunResult, times: np.ndarray) -> np.ndarray:
    """The index of the last logged sample at or before each time (the first before the
    start)."""
    return np.maximum(np.searchsorted(result.t, times, side="right") - 1, 0)


def measured_at(result: RunResult, times: np.ndarray) -> np.ndarray:
    """The measured image points (frames × N × 2) held at each time."""
    return result.measured_image_points[sample_at(result, times)].reshape(len(times), -1, 2)


def _svg(result: RunResult, frames: np.ndarray, run: int) -> str:
    width, height = result.scenario.camera.image_size_px
    radius = 0.012 * max(width, height)
    parts = [f'<svg viewBox="0 0 {width:g} {height:g}" width="{PANEL_WIDTH_PX}" '
             f'height="{PANEL_WIDTH_PX * height / width:.0f}" style="background:#fff">',
             f'<rect x="0" y="0" width="{width:g}" height="{height:g}" fill="none" '
             f'stroke="#444" stroke-width="{radius / 2:.1f}"/>']
    for u, v in result.s_star.reshape(-1, 2):
        parts.append(f'<circle cx="{u:.1f}" cy="{v:.1f}" r="{1.6 * radius:.1f}" fill="none" '
                     f'stroke="{GOAL_COLOUR}" stroke-width="{radius / 2:.1f}"/>')
    for k, (u, v) in enumerate(frames[0]):
        shown = "visible" if np.isfinite(u) and np.isfinite(v) else "hidden"
        parts.append(f'<circle id="drake-vs-view-{run}-{k}" cx="{np.nan_to_num(u):.1f}" '
                     f'cy="{np.nan_to_num(v):.1f}" r="{radius:.1f}" fill="{MEASURED_COLOUR}" '
                     f'visibility="{shown}"/>')
    parts.append("</svg>")
    return "".join(parts)


def camera_view_panel(results: list[RunResult], times: np.ndarray, fps: int) -> str:
    """The panels (HTML) for the runs, animated at ``times`` (the replay's frames)."""
    frames = [measured_at(result, times) for result in results]
    data = [[[[None if not np.isfinite(x) else round(float(x), 2) for x in point]
              for point in frame] for frame in run] for run in frames]
    panels = "".join(
        f'<div style="margin:0 3px;width:{PANEL_WIDTH_PX}px"><div style="white-space:nowrap;'
        f'overflow:hidden">{html.escape(law_name(r.scenario.method))}</div>{_svg(r, f, i)}'
        "</div>" for i, (r, f) in enumerate(zip(results, frames, strict=True)))
    script = f"""<script>
(function () {{
  const runs = {json.dumps(data)};
  const fps = {fps};
  function draw() {{
    const time = (typeof viewer !== "undefined" && viewer.animator) ? viewer.animator.time : 0;
    runs.forEach(function (frames, run) {{
      const frame = frames[Math.max(0, Math.min(frames.length - 1, Math.round(time * fps)))];
      frame.forEach(function (point, k) {{
        const dot = document.getElementById("drake-vs-view-" + run + "-" + k);
        if (point[0] === null || point[1] === null) {{
          dot.setAttribute("visibility", "hidden");
        }} else {{
          dot.setAttribute("visibility", "visible");
          dot.setAttribute("cx", point[0]);
          dot.setAttribute("cy", point[1]);
        }}
      }});
    }});
    requestAnimationFrame(draw);
  }}
  draw();
}})();
</script>"""
    return (f'<div id="drake-vs-camera-views" style="position:fixed;bottom:10px;right:10px;'
            f'background:rgba(255,255,255,0.85);padding:6px;font:11px sans-serif;z-index:10">'
            f'<div>The cameras\' views: <span style="color:{GOAL_COLOUR}">○</span> goal image, '
            f'<span style="color:{MEASURED_COLOUR}">●</span> measured</div>'
            f'<div style="display:flex">{panels}</div></div>' + script)
