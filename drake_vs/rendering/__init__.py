"""The camera that sees pixels (docs/camera-realism.md): the target rendered by Drake's VTK
engine and its dots tracked from frame to frame."""
