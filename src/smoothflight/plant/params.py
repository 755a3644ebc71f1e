"""X-Cell parameters as data (S1 Table 15.1, ``data/xcell.yaml``) and their numba-friendly array.

``load_params()`` reads the packaged file (or another one) into the frozen ``XCellParams``;
``to_array()`` turns it into the float64 vector the compiled equations index with the
constants below (derived quantities such as solidity and disc area are computed once here).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from smoothflight.plant.errors import PlantError
from smoothflight.plant.rotor import inflow_bound
from smoothflight.user_files import parameter_float, read_parameter_file


@dataclass(frozen=True)
class XCellParams:
    """One vehicle; field names carry units, ``data/xcell.yaml`` gives each value's source."""

    gravity_m_s2: float
    air_density_kg_m3: float
    mass_full_kg: float
    fuel_capacity_kg: float
    fuel_burn: float
    fuel_consumption_kg_per_j: float
    inertia_xx_full_kg_m2: float
    inertia_yy_full_kg_m2: float
    inertia_zz_full_kg_m2: float
    inertia_xx_empty_kg_m2: float
    inertia_yy_empty_kg_m2: float
    inertia_zz_empty_kg_m2: float
    mr_radius_m: float
    mr_chord_m: float
    mr_blades: float
    mr_lift_slope_per_rad: float
    mr_profile_drag: float
    mr_ct_max: float
    mr_hub_stiffness_nm_per_rad: float
    mr_hub_height_m: float
    mr_nominal_speed_rad_s: float
    mr_wake_coefficient: float
    inflow_relaxation: float
    inflow_lambda_sq_floor: float
    inflow_tolerance: float
    inflow_max_iterations: float
    rotor_aero_min_speed_rad_s: float
    fb_lock_number: float
    lat_flap_gain_rad_per_rad: float
    lon_flap_gain_rad_per_rad: float
    flap_speed_scaling: float
    tr_radius_m: float
    tr_chord_m: float
    tr_blades: float
    tr_lift_slope_per_rad: float
    tr_profile_drag: float
    tr_ct_max: float
    tr_gear_ratio: float
    tr_pitch_trim_rad: float
    tr_arm_m: float
    tr_height_m: float
    tr_wake_factor_full: float
    vf_area_m2: float
    vf_lift_slope_per_rad: float
    vf_tail_wash_fraction: float
    ht_area_m2: float
    ht_lift_slope_per_rad: float
    ht_arm_m: float
    fus_area_x_m2: float
    fus_area_y_m2: float
    fus_area_z_m2: float
    engine_power_max_w: float
    engine_power_idle_w: float
    engine_full_torque_speed_rad_s: float
    rotor_inertia_kg_m2: float
    governor_kp_s_per_rad: float
    governor_ki_per_rad: float
    collective_max_rad: float
    lon_cyclic_max_rad: float
    lat_cyclic_max_rad: float
    tail_pitch_cmd_max_rad: float
    cg_height_m: float

    @property
    def mass_empty_kg(self) -> float:
        return self.mass_full_kg - self.fuel_capacity_kg

    def replace(self, **changes: float) -> XCellParams:
        """A copy with some fields changed (validated like a file)."""
        unknown = sorted(set(changes) - set(FIELD_NAMES))
        if unknown:
            raise PlantError("parameters", "unknown parameter", unknown[0])
        values = {**dataclasses.asdict(self), **{k: float(v) for k, v in changes.items()}}
        _check_values(values, "parameters")
        return XCellParams(**values)


FIELD_NAMES = tuple(f.name for f in dataclasses.fields(XCellParams))

NON_NEGATIVE = frozenset(
    {"fuel_capacity_kg", "fuel_consumption_kg_per_j", "engine_power_idle_w", "air_density_kg_m3",
     "vf_area_m2", "ht_area_m2", "fus_area_x_m2", "fus_area_y_m2", "fus_area_z_m2",
     "vf_tail_wash_fraction", "flap_speed_scaling", "mr_hub_stiffness_nm_per_rad",
     "governor_kp_s_per_rad", "governor_ki_per_rad", "tr_pitch_trim_rad", "tr_wake_factor_full"}
)
"""Fields that may be zero (a vacuum test sets ρ = 0, a bare fuselage sets an area to 0)."""

PACKAGED_FILE = "xcell.yaml"


def _check_values(values: Mapping[str, float], source: str) -> None:
    for name, value in values.items():
        if not math.isfinite(value):
            raise PlantError(source, "value must be a finite number", name)
        if name in NON_NEGATIVE:
            if value < 0.0:
                raise PlantError(source, "value must be >= 0", name)
        elif name == "fuel_burn":
            if value not in (0.0, 1.0):
                raise PlantError(source, "value must be 0 (off) or 1 (on)", name)
        elif value <= 0.0:
            raise PlantError(source, "value must be > 0", name)
    if values["fuel_capacity_kg"] >= values["mass_full_kg"]:
        raise PlantError(source, "fuel capacity must be less than the full mass", "fuel_capacity_kg")
    if values["tr_height_m"] >= values["mr_hub_height_m"]:
        raise PlantError(source, "the tail rotor must sit below the main-rotor hub", "tr_height_m")
    if values["engine_power_idle_w"] > values["engine_power_max_w"]:
        raise PlantError(source, "idle power must not exceed maximum power", "engine_power_idle_w")


def load_params(path: str | Path | None = None) -> XCellParams:
    """Read a parameter file (default: the packaged X-Cell file); every field must be present."""
    document, source = read_parameter_file(path, PACKAGED_FILE, PlantError)
    if not isinstance(document, dict):
        raise PlantError(source, "must be a mapping of parameter name to {value, source}")
    values: dict[str, float] = {}
    for name, entry in document.items():
        if name not in FIELD_NAMES:
            raise PlantError(source, "unknown parameter", str(name))
        if not isinstance(entry, dict) or "value" not in entry or "source" not in entry:
            raise PlantError(source, "entry must be {value: number, source: text}", name)
        values[name] = parameter_float(entry["value"], source, name, PlantError)
    missing = [name for name in FIELD_NAMES if name not in values]
    if missing:
        raise PlantError(source, "missing parameter", missing[0])
    _check_values(values, source)
    return XCellParams(**values)


# Index constants of the parameter array: raw values first (same meaning as the fields), then
# quantities derived once in ``to_array`` (from the raw values; change a value through
# ``XCellParams.replace`` and ``to_array`` so that they follow).
(
    GRAVITY, RHO, M_EMPTY, FUEL_CAPACITY, FUEL_BURN, FUEL_RATE,
    IXX_FULL, IYY_FULL, IZZ_FULL, IXX_EMPTY, IYY_EMPTY, IZZ_EMPTY,
    R_MR, A_MR, CD0_MR, CTMAX_MR, K_BETA, H_MR, OMEGA_NOM, ETA_W,
    F_J, LAMBDA_SQ_FLOOR, INFLOW_TOL, INFLOW_MAX_ITER, OMEGA_AERO_MIN,
    GAMMA_FB, B_LAT, A_LON, K_MU,
    R_TR, A_TR, CD0_TR, CTMAX_TR, N_TR, DR_TRIM, L_TR, H_TR, K_LAMBDA_FULL,
    S_VF, CLA_VF, EPS_VF, S_HT, CLA_HT, L_HT, S_X, S_Y, S_Z,
    P_MAX, P_IDLE, OMEGA_KNEE, I_ROT, KP, KI,
    COL_MAX, LON_MAX, LAT_MAX, PED_MAX, CG_HEIGHT,
    SIGMA_MR, DISC_MR, SIGMA_TR, DISC_TR, F_T, G_I, G_F,
    A_SIGMA_MR, CD0_SIGMA_MR, INFLOW_BOUND_MR, A_SIGMA_TR, CD0_SIGMA_TR, INFLOW_BOUND_TR,
    IXX_PER_FUEL, IYY_PER_FUEL, IZZ_PER_FUEL,
    N_PARAMS,
) = range(75)


def to_array(params: XCellParams) -> np.ndarray:
    """The float64 vector the compiled plant reads (index constants of this module)."""
    p = params
    out = np.empty(N_PARAMS)
    out[GRAVITY] = p.gravity_m_s2
    out[RHO] = p.air_density_kg_m3
    out[M_EMPTY] = p.mass_empty_kg
    out[FUEL_CAPACITY] = p.fuel_capacity_kg
    out[FUEL_BURN] = p.fuel_burn
    out[FUEL_RATE] = p.fuel_consumption_kg_per_j
    out[IXX_FULL] = p.inertia_xx_full_kg_m2
    out[IYY_FULL] = p.inertia_yy_full_kg_m2
    out[IZZ_FULL] = p.inertia_zz_full_kg_m2
    out[IXX_EMPTY] = p.inertia_xx_empty_kg_m2
    out[IYY_EMPTY] = p.inertia_yy_empty_kg_m2
    out[IZZ_EMPTY] = p.inertia_zz_empty_kg_m2
    out[R_MR] = p.mr_radius_m
    out[A_MR] = p.mr_lift_slope_per_rad
    out[CD0_MR] = p.mr_profile_drag
    out[CTMAX_MR] = p.mr_ct_max
    out[K_BETA] = p.mr_hub_stiffness_nm_per_rad
    out[H_MR] = p.mr_hub_height_m
    out[OMEGA_NOM] = p.mr_nominal_speed_rad_s
    out[ETA_W] = p.mr_wake_coefficient
    out[F_J] = p.inflow_relaxation
    out[LAMBDA_SQ_FLOOR] = p.inflow_lambda_sq_floor
    out[INFLOW_TOL] = p.inflow_tolerance
    out[INFLOW_MAX_ITER] = p.inflow_max_iterations
    out[OMEGA_AERO_MIN] = p.rotor_aero_min_speed_rad_s
    out[GAMMA_FB] = p.fb_lock_number
    out[B_LAT] = p.lat_flap_gain_rad_per_rad
    out[A_LON] = p.lon_flap_gain_rad_per_rad
    out[K_MU] = p.flap_speed_scaling
    out[R_TR] = p.tr_radius_m
    out[A_TR] = p.tr_lift_slope_per_rad
    out[CD0_TR] = p.tr_profile_drag
    out[CTMAX_TR] = p.tr_ct_max
    out[N_TR] = p.tr_gear_ratio
    out[DR_TRIM] = p.tr_pitch_trim_rad
    out[L_TR] = p.tr_arm_m
    out[H_TR] = p.tr_height_m
    out[K_LAMBDA_FULL] = p.tr_wake_factor_full
    out[S_VF] = p.vf_area_m2
    out[CLA_VF] = p.vf_lift_slope_per_rad
    out[EPS_VF] = p.vf_tail_wash_fraction
    out[S_HT] = p.ht_area_m2
    out[CLA_HT] = p.ht_lift_slope_per_rad
    out[L_HT] = p.ht_arm_m
    out[S_X] = p.fus_area_x_m2
    out[S_Y] = p.fus_area_y_m2
    out[S_Z] = p.fus_area_z_m2
    out[P_MAX] = p.engine_power_max_w
    out[P_IDLE] = p.engine_power_idle_w
    out[OMEGA_KNEE] = p.engine_full_torque_speed_rad_s
    out[I_ROT] = p.rotor_inertia_kg_m2
    out[KP] = p.governor_kp_s_per_rad
    out[KI] = p.governor_ki_per_rad
    out[COL_MAX] = p.collective_max_rad
    out[LON_MAX] = p.lon_cyclic_max_rad
    out[LAT_MAX] = p.lat_cyclic_max_rad
    out[PED_MAX] = p.tail_pitch_cmd_max_rad
    out[CG_HEIGHT] = p.cg_height_m
    out[SIGMA_MR] = p.mr_blades * p.mr_chord_m / (math.pi * p.mr_radius_m)
    out[DISC_MR] = math.pi * p.mr_radius_m**2
    out[SIGMA_TR] = p.tr_blades * p.tr_chord_m / (math.pi * p.tr_radius_m)
    out[DISC_TR] = math.pi * p.tr_radius_m**2
    # Fin blockage of the tail rotor (S1 §15.4.6): f_t = 1 − 3/4 · S_vf / (π R_tr²).
    out[F_T] = 1.0 - 0.75 * p.vf_area_m2 / (math.pi * p.tr_radius_m**2)
    # Wake-boundary slopes u/(V_imr − w) at which the tail rotor enters / is fully in the main
    # rotor wake (S1 §15.4.6). Decision: the vertical gap from the rotor plane down to the tail
    # hub is h_mr − h_tr, not h_tr as printed (h_tr is the tail's height above the c.g., which
    # has no place in the wake geometry).
    gap_m = p.mr_hub_height_m - p.tr_height_m
    out[G_I] = (p.tr_arm_m - p.mr_radius_m - p.tr_radius_m) / gap_m
    out[G_F] = (p.tr_arm_m - p.mr_radius_m + p.tr_radius_m) / gap_m
    # Per-rotor products the derivative would otherwise form at every evaluation.
    out[A_SIGMA_MR] = p.mr_lift_slope_per_rad * out[SIGMA_MR]
    out[CD0_SIGMA_MR] = p.mr_profile_drag * out[SIGMA_MR]
    out[INFLOW_BOUND_MR] = inflow_bound(p.mr_ct_max, p.mr_wake_coefficient, p.inflow_lambda_sq_floor)
    out[A_SIGMA_TR] = p.tr_lift_slope_per_rad * out[SIGMA_TR]
    out[CD0_SIGMA_TR] = p.tr_profile_drag * out[SIGMA_TR]
    out[INFLOW_BOUND_TR] = inflow_bound(p.tr_ct_max, p.mr_wake_coefficient, p.inflow_lambda_sq_floor)
    # Inertia grows linearly with the fuel on board (paper §3): kg·m² per kg, 0 without a tank.
    for per_fuel, full, empty in ((IXX_PER_FUEL, IXX_FULL, IXX_EMPTY), (IYY_PER_FUEL, IYY_FULL, IYY_EMPTY),
                                  (IZZ_PER_FUEL, IZZ_FULL, IZZ_EMPTY)):
        out[per_fuel] = (out[full] - out[empty]) / p.fuel_capacity_kg if p.fuel_capacity_kg > 0.0 else 0.0
    return out
