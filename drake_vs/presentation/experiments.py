"""The paper's figures by the names ``drake-vs experiment`` takes, one experiments/ script
each (docs/command-line.md). Plain names only: the command line lists them without loading
the simulating code."""

# Script name → the task whose sweep it draws (None: Fig. 7's trajectory runs alone; "arm":
# the arm study alone).
EXPERIMENTS: dict[str, str | None] = {
    "fig2_optical_axis_rotation": "optical-axis-rotation",
    "fig3_optical_axis_translation": "optical-axis-translation",
    "fig4_y_axis_rotation": "y-axis-rotation",
    "fig5_feature_plane_rotation": "feature-plane-rotation",
    "fig6_general_motion": "general-motion",
    "fig7_general_motion_trajectories": None,
    "arm_joint_limits": "arm",
}
