"""The arm of a run made on an arm (``Scenario.arm``), as the Meshcat replay draws it.

Each body (link L) of the model is one Meshcat path, moved by its pose X_WL from forward
kinematics, carrying a grey cylinder to each child link's origin and, where a joint turns
it, a sphere in the run's colour at its origin (the joint). The base link, welded to the
world at the arm's base pose X_WB, is drawn once on a grey pedestal. The camera of such a run
is drawn at the arm's camera frame, the forward kinematics of the same joint positions, so the
two coincide in every frame.
"""

import dataclasses as dc

import numpy as np
from pydrake.common.eigen_geometry import Quaternion
from pydrake.geometry import Cylinder, Meshcat, Rgba, Sphere
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.tree import BodyIndex, RigidBody

from drake_vs.arm.model import ArmModel
from drake_vs.simulation.simulate import RunResult

ARM_GREY = (0.62, 0.62, 0.62)
# The arm's drawing, m: link cylinders, joint spheres, and the pedestal under the base frame.
LINK_RADIUS_M = 0.02
JOINT_RADIUS_M = 0.032
BASE_RADIUS_M = 0.08
BASE_HEIGHT_M = 0.06
# The logged camera pose and the arm's forward kinematics of the logged joints must agree.
ARM_CAMERA_TOLERANCE = 1e-6  # m and rad


def arm_shown(result: RunResult) -> bool:
    """Whether the replay draws the run's arm: a run on an arm with a finite joint
    trajectory (not one that could not start because the arm cannot reach its pose)."""
    q = result.joint_positions
    return (result.scenario.arm is not None and q is not None and len(q) > 0
            and bool(np.all(np.isfinite(q))))


@dc.dataclass
class ArmDrawing:
    """The links of an arm model as the replay draws them."""

    model: ArmModel
    base: RigidBody  # welded to the world at X_WB: drawn once, not animated
    moving: list[RigidBody]  # every other link: one animated Meshcat path each
    # (parent, child, turned by a joint) for each joint but the world-to-base weld.
    joints: list[tuple[RigidBody, RigidBody, bool]]

    @classmethod
    def of(cls, model: ArmModel) -> "ArmDrawing":
        plant = model.plant
        world = plant.world_body().index()
        joints = [plant.get_joint(index) for index in plant.GetJointIndices()]
        base = next(j.child_body() for j in joints if j.parent_body().index() == world)
        inner = [(j.parent_body(), j.child_body(), j.num_positions() > 0)
                 for j in joints if j.parent_body().index() != world]
        return cls(model, base, [child for _, child, _ in inner], inner)

    def X_WL(self, q: np.ndarray) -> dict[BodyIndex, RigidTransform]:
        """The pose in W of every link L (the base and the moving ones) at joint positions q,
        by body index."""
        X_WL = self.model.X_WL_links(q)  # body-index order, the plant's world left out
        return {body.index(): X_WL[int(body.index()) - 1]
                for body in [self.base, *self.moving]}


def arm_path(root: str, body: RigidBody) -> str:
    """The Meshcat path of a link of the arm drawn under ``root``."""
    return f"{root}/arm/{body.name().replace('/', '_')}"


def _pose_error(X_WC: RigidTransform, p_WC: np.ndarray, q_WC: np.ndarray) -> float:
    """The larger of the position (m) and rotation (rad) differences of X_WC from a logged
    camera pose (p_WC, and q_WC the unit quaternion w, x, y, z of R_WC)."""
    R_WC_logged = RotationMatrix(Quaternion(q_WC / np.linalg.norm(q_WC)))
    angle = X_WC.rotation().InvertAndCompose(R_WC_logged).ToAngleAxis().angle()
    return max(float(np.linalg.norm(X_WC.translation() - p_WC)), abs(float(angle)))


def draw_arm(meshcat: Meshcat, root: str, result: RunResult, rgb) -> ArmDrawing:
    """The arm's static geometry under ``root``/arm, its joints in ``rgb``.

    Raises:
        ValueError: if the forward kinematics of the logged joint positions is not the
            logged camera pose at some step (within ``ARM_CAMERA_TOLERANCE``).
    """
    drawing = ArmDrawing.of(result.arm_model)
    for k, q in enumerate(result.joint_positions):
        error = _pose_error(drawing.model.X_WC(q), result.p_WC[k], result.q_WC[k])
        if not error <= ARM_CAMERA_TOLERANCE:
            raise ValueError(
                f"replay: the {result.scenario.method} run's arm does not carry its camera: "
                f"forward kinematics of the logged joint positions at t = {result.t[k]:.4g} s "
                f"is {error:.3g} from the logged camera pose")
    X_WL = drawing.X_WL(result.joint_positions[0])
    base_path = arm_path(root, drawing.base)
    meshcat.SetTransform(base_path, X_WL[drawing.base.index()])
    meshcat.SetObject(f"{base_path}/pedestal", Cylinder(BASE_RADIUS_M, BASE_HEIGHT_M),
                      Rgba(*ARM_GREY, 1.0))
    meshcat.SetTransform(f"{base_path}/pedestal",
                         RigidTransform([0.0, 0.0, -BASE_HEIGHT_M / 2]))
    grey, colour = Rgba(*ARM_GREY, 1.0), Rgba(*rgb, 1.0)
    for parent, child, turned in drawing.joints:
        # The child link K's origin in its parent P: fixed, as each joint's origin is in P.
        p_PK = X_WL[parent.index()].InvertAndCompose(X_WL[child.index()]).translation()
        length = float(np.linalg.norm(p_PK))
        if length > 1e-9:
            link = f"{arm_path(root, parent)}/link_to_{child.name().replace('/', '_')}"
            meshcat.SetObject(link, Cylinder(LINK_RADIUS_M, length), grey)
            meshcat.SetTransform(link, RigidTransform(RotationMatrix.MakeFromOneVector(p_PK, 2),
                                                      p_PK / 2))
        if turned:
            meshcat.SetObject(f"{arm_path(root, child)}/joint", Sphere(JOINT_RADIUS_M),
                              colour)
    return drawing
