"""Hand-made rows of a study's table, for the tests of its reports."""


def row(method: str, converged: bool, **fields) -> dict:
    """A run of the table: converged (in 2 s + 1 s per 10 of its amount), or at the horizon."""
    time_s = 2.0 + fields.get("amount", 0.0) / 10
    return {"method": method, "termination": "converged" if converged else "horizon",
            "time_to_convergence_s": time_s if converged else None, "features_left_image": False,
            "max_feature_excursion_px": 300.0, "initial_feature_excursion_px": 300.0,
            "max_camera_excursion_m": 0.0, "max_camera_rotation_deg": fields.get("amount", 0.0),
            "path_length_ratio": 1.1 if converged else None, **fields}
