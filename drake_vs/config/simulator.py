"""The integrator's settings of a run: Drake's SimulatorConfig, its default, checked."""

import math

from pydrake.systems.analysis import GetIntegrationSchemes, SimulatorConfig

from drake_vs.errors import ConfigError

# Integration schemes of Drake that can run a servo loop (CENIC needs a MultibodyPlant).
INTEGRATION_SCHEMES = tuple(s for s in GetIntegrationSchemes() if s != "cenic")


def check_simulator_config(config: SimulatorConfig) -> None:
    """Raise ConfigError for a SimulatorConfig that cannot run a servo loop from t = 0."""
    if config.integration_scheme not in INTEGRATION_SCHEMES:
        raise ConfigError(f"unknown simulator_config.integration_scheme "
                          f"{config.integration_scheme!r}; choose one of: "
                          + ", ".join(INTEGRATION_SCHEMES))
    if config.start_time != 0.0:
        raise ConfigError("simulator_config.start_time must be 0 (every run starts at t = 0)")
    if not (math.isfinite(config.target_realtime_rate) and config.target_realtime_rate >= 0):
        raise ConfigError("simulator_config.target_realtime_rate must be a finite number >= 0")


def default_simulator_config() -> SimulatorConfig:
    """The standard integrator (docs/setup.md): Dormand–Prince 5(4) (like Simulink's ode45),
    max step 0.1 s, accuracy 1e-4."""
    return SimulatorConfig(integration_scheme="runge_kutta5", max_step_size=0.1, accuracy=1e-4)
