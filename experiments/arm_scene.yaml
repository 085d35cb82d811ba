# One run with the camera on the PUMA 560, in the arm study's scene: the standard set-up
# (docs/setup.md) scaled by 0.3 so that the camera's paths fit the arm's reach. The images are
# those of the standard set-up; translation amounts scale too (0.3 m here = 1 m there).
#   drake-vs run --method ibvs --task general-motion --amount 60 \
#       --config experiments/arm_scene.yaml
target:
  points_O:
    - [0.075, 0.075, 0.0]
    - [-0.075, 0.075, 0.0]
    - [-0.075, -0.075, 0.0]
    - [0.075, -0.075, 0.0]
    - [0.0375, 0.0, 0.015]
    - [-0.0375, 0.0375, -0.015]
X_OD:
  translation: [0.0, 0.0, -0.45]
arm: {}
