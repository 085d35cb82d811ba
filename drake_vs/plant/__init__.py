"""The camera as the plant that the laws drive: its kinematics, its analytic projection of the
target, and the world frames that every loop shares (docs/architecture.md)."""
