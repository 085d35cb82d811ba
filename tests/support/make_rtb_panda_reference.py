"""Write tests/arm/rtb_panda_reference.json: the Panda of Peter Corke's Robotics Toolbox for
Python, an implementation independent of drake_vs, at 20 random configurations — its flange
pose by its modified-DH model and by Franka's URDF (its ``panda_link8``), its gravity load
and its joint-space inertia (both from its DH model's dynamic parameters).

Not a test, and not run by the tests (the toolbox is no dependency of drake_vs): run it in a
venv that has ``roboticstoolbox-python`` (1.5.0 made the file),

    python tests/support/make_rtb_panda_reference.py

and tests/arm/test_panda_model.py compares drake_vs's model with what it wrote.
"""

import json
from pathlib import Path

import numpy as np
import roboticstoolbox as rtb

OUT = Path(__file__).resolve().parents[1] / "arm" / "rtb_panda_reference.json"


def main() -> None:
    dh, urdf = rtb.models.DH.Panda(), rtb.models.Panda()
    rng = np.random.default_rng(11)
    configurations = rng.uniform(dh.qlim[0], dh.qlim[1], (20, 7))
    tool_inverse = np.linalg.inv(dh.tool.A)  # its gripper offset, beyond the flange
    reference = {
        "source": f"roboticstoolbox-python {rtb.__version__}: models.DH.Panda, models.Panda",
        "q": configurations.tolist(),
        "flange_by_dh": [(dh.fkine(q).A @ tool_inverse).tolist() for q in configurations],
        "flange_by_urdf": [urdf.fkine(q, end="panda_link8").A.tolist()
                           for q in configurations],
        "gravity_load": [dh.gravload(q).tolist() for q in configurations],
        "inertia": [dh.inertia(q).tolist() for q in configurations],
    }
    OUT.write_text(json.dumps(reference, indent=1) + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()
