"""State estimation (Fig. 2): an error-state extended Kalman filter on the sensor suite.

``initialise_at_rest`` (Off/Ground, §6.1), then one ``step`` per IMU tick; ``estimate_as_plant_state``
hands x̂ to the autopilot in the plant's state order.
"""

from smoothflight.estimation.ekf import EkfConfig, EstimationError, EstimatorState, step
from smoothflight.estimation.initialise import initialise_at_rest, initialise_from
from smoothflight.estimation.output import estimate_as_plant_state, sonar_height

__all__ = [
    "EkfConfig",
    "EstimationError",
    "EstimatorState",
    "estimate_as_plant_state",
    "initialise_at_rest",
    "initialise_from",
    "sonar_height",
    "step",
]
