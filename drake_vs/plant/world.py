"""The world of the standard set-up (docs/setup.md): the frames every loop shares."""

from pydrake.math import RigidTransform

# The target frame O is the world frame W.
X_WO = RigidTransform()
