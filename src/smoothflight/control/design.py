"""Gain design: PID parameters by pole placement on per-axis models read off the plant's linearisation,
in hover and, for the forward-flight set scheduled on speed, at several level-flight speeds.

Each loop of the cascade is closed about a low-order model whose coefficients come from the
plant's linearisation (``AxisModel``), and its (Kp, Ti, Td) are the closed-form solution that puts
the closed-loop poles where a ``LoopSpec`` says (docs/control.md derives each line):

    roll, pitch  φ̇ = K_att δ (quasi-static rate response), PD with D on the rate:
                 Kp = ω_att (1 + ρ) / K_att, Td = ρ / (K_att Kp): one pole at −ω_att, and
                 ρ = K_att Kp Td the rate-loop gain that damps the rotor–fuselage mode
    vel          v̇ = X_u v + a (attitude loop fast), PI: s² + (−X_u + Kp) s + Kp/Ti = s² + 2ζω_v s + ω_v²
    pos          ẋ = v (velocity loop fast), P: pole at −ω_x, Kp = ω_x
    climb        ċ = Z_w c + K_col δ_col, PI: s² + (−Z_w + K_col Kp) s + K_col Kp / Ti = s² + 2ζω_c s + ω_c²
    alt          ż = climb (climb loop fast), P: Kp = ω_z
    yaw          ṙ = N_r r + N_ped δ_ped, PID with D on ψ̇:
                 s³ + (−N_r + N_ped Kp Td) s² + N_ped Kp s + N_ped Kp / Ti = (s² + 2ζω_ψ s + ω_ψ²)(s + ω_i)
    gov          S1's identified governor (Table 15.1: 0.01 s/rad, 0.02 1/rad of throttle fraction)

Kd (the derivative relaxation) is A&H's usual N = 10 where there is derivative action.

The forward set is designed with the same specs on the model of each speed of
``FORWARD_SPEEDS_MPS`` (trimmed in level flight and linearised there); the scheduler interpolates
between them on the horizontal speed (``control.schedule``).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import cast

import numpy as np

from smoothflight import envelope
from smoothflight.control.pid import PidGains
from smoothflight.plant.state import A1, B1, OMEGA, P, Q, R, U, W

KD_DEFAULT = 10.0
"""Derivative relaxation N: the derivative filter's time constant is Td / N (A&H: N = 8 … 20)."""


@dataclass(frozen=True)
class AxisModel:
    """Per-axis coefficients from the linearisation, per unit of normalised stick."""

    k_roll_radps: float
    """K_att for roll: steady roll rate per unit δ_lat (rad/s)."""
    k_pitch_radps: float
    """K_att for pitch: steady pitch rate per unit δ_lon (rad/s)."""
    z_w_per_s: float
    """Z_w: heave damping (1/s, negative)."""
    k_col_mps2: float
    """K_col = −Z_col: climb acceleration per unit δ_col (m/s²)."""
    n_r_per_s: float
    """N_r: yaw damping (1/s, negative)."""
    n_ped_radps2: float
    """N_ped: yaw acceleration per unit δ_ped (rad/s²)."""
    gov_kp: float
    """Governor proportional gain per unit δ_t (1/(rad/s))."""
    gov_ti_s: float
    """Governor integral time (s)."""
    x_u_per_s: float = 0.0
    """X_u: drag damping of the forward speed (1/s, negative)."""


@dataclass(frozen=True)
class LoopSpec:
    """Closed-loop targets of one gain set (rad/s and damping ratios)."""

    omega_att: float
    rate_ratio: float
    omega_vel: float
    zeta_vel: float
    omega_pos: float
    omega_climb: float
    zeta_climb: float
    omega_alt: float
    omega_yaw: float
    zeta_yaw: float
    omega_yaw_i: float


def attitude_pd(k_att: float, omega: float, rho: float) -> PidGains:
    """Kp = ω(1 + ρ)/K, Td = ρ/(K Kp): the first-order closed loop ω/(s + ω) on φ̇ = K δ."""
    kp = omega * (1.0 + rho) / k_att
    return PidGains(kp, float("inf"), rho / (k_att * kp), KD_DEFAULT)


def integrator_pi(omega: float, zeta: float) -> PidGains:
    """PI on ẏ = u: s² + Kp s + Kp/Ti = s² + 2ζω s + ω²."""
    kp = 2.0 * zeta * omega
    return PidGains(kp, kp / omega**2, 0.0, KD_DEFAULT)


def first_order_pi(gain: float, damping: float, omega: float, zeta: float) -> PidGains:
    """PI on ẏ = a y + K u (a = ``damping``): s² + (−a + K Kp) s + K Kp/Ti = s² + 2ζω s + ω²."""
    kp = (2.0 * zeta * omega + damping) / gain
    return PidGains(kp, gain * kp / omega**2, 0.0, KD_DEFAULT)


def proportional(omega: float) -> PidGains:
    """P on ẏ = u: pole at −ω."""
    return PidGains(omega, float("inf"), 0.0, KD_DEFAULT)


def yaw_pid(n_ped: float, n_r: float, omega: float, zeta: float, omega_i: float) -> PidGains:
    """PID, D on ψ̇, on ṙ = N_r r + N_ped δ: poles (s² + 2ζω s + ω²)(s + ω_i)."""
    kp = (omega**2 + 2.0 * zeta * omega * omega_i) / n_ped
    ti = kp * n_ped / (omega**2 * omega_i)
    td = (2.0 * zeta * omega + omega_i + n_r) / (n_ped * kp)
    return PidGains(kp, ti, td, KD_DEFAULT)


def design_set(model: AxisModel, spec: LoopSpec) -> dict[str, PidGains]:
    """The gains of every loop (``autopilot.LOOPS``) for one gain set."""
    pos = proportional(spec.omega_pos)
    vel = first_order_pi(1.0, model.x_u_per_s, spec.omega_vel, spec.zeta_vel)
    return {
        "pos_n": pos,
        "pos_e": pos,
        "vel_n": vel,
        "vel_e": vel,
        "roll": attitude_pd(model.k_roll_radps, spec.omega_att, spec.rate_ratio),
        "pitch": attitude_pd(model.k_pitch_radps, spec.omega_att, spec.rate_ratio),
        "alt": proportional(spec.omega_alt),
        "climb": first_order_pi(model.k_col_mps2, model.z_w_per_s, spec.omega_climb, spec.zeta_climb),
        "yaw": yaw_pid(model.n_ped_radps2, model.n_r_per_s, spec.omega_yaw, spec.zeta_yaw, spec.omega_yaw_i),
        "gov": PidGains(model.gov_kp, model.gov_ti_s, 0.0, KD_DEFAULT),
    }


SPECS: dict[str, LoopSpec] = {
    "takeoff": LoopSpec(3.0, 0.45, 0.8, 0.8, 0.5, 2.0, 0.8, 0.8, 5.0, 0.8, 0.4),
    "hover": LoopSpec(3.0, 0.45, 1.0, 0.8, 0.7, 2.5, 0.8, 1.0, 5.0, 0.8, 0.5),
    "forward": LoopSpec(3.0, 0.45, 1.0, 0.8, 0.6, 2.5, 0.8, 1.0, 6.0, 0.8, 0.5),
    "landing": LoopSpec(3.0, 0.45, 0.8, 0.8, 0.5, 2.0, 0.9, 0.8, 5.0, 0.8, 0.4),
}
"""The closed-loop targets of each gain set (rad/s): the design's only free choices."""

MODE_SETS = {
    "Off": "takeoff",
    "Ground": "takeoff",
    "Runup": "takeoff",
    "Takeoff": "takeoff",
    "Hover": "hover",
    "WP_follow": "forward",
    "WP_land": "landing",
    "Descent": "landing",
    "Pilot_assist": "hover",
    "End": "hover",
}
"""m_0 → gain set. On the ground the loops only track, so they already carry the takeoff set."""

FORWARD_SPEEDS_MPS = (0.0, 5.0, 10.0, envelope.MAX_SPEED_MPS)
"""Level-flight speeds the forward set is designed at: hover to the fastest level trim of the
X-Cell model (``smoothflight trim``, ``envelope.MAX_SPEED_MPS``), where the model's coefficients
move by tens of per cent (Z_w −0.81 → −1.94 1/s, N_r −0.99 → −2.30 1/s)."""
FORWARD_SET = "forward"
"""The speed-scheduled set; its design points are named ``forward@V`` (V in m/s)."""

OUTPUT_RANGES = {
    "pos_n": (-envelope.MAX_VELOCITY_COMMAND_MPS, envelope.MAX_VELOCITY_COMMAND_MPS),
    "pos_e": (-envelope.MAX_VELOCITY_COMMAND_MPS, envelope.MAX_VELOCITY_COMMAND_MPS),
    "vel_n": (-envelope.MAX_ACCEL_COMMAND_MPS2, envelope.MAX_ACCEL_COMMAND_MPS2),
    "vel_e": (-envelope.MAX_ACCEL_COMMAND_MPS2, envelope.MAX_ACCEL_COMMAND_MPS2),
    "roll": (-1.0, 1.0),
    "pitch": (-1.0, 1.0),
    "alt": (-envelope.MAX_CLIMB_COMMAND_MPS, envelope.MAX_CLIMB_COMMAND_MPS),
    "climb": (-1.0, 1.0),
    "yaw": (-1.0, 1.0),
    "gov": (-1.0, 1.0),
}
"""Output limits (``smoothflight.envelope``, which the validator checks plans against): velocity
commands (m/s), acceleration commands (m/s², per axis; the cascade bounds the horizontal vector by
the same), climb-rate commands (m/s) and the normalised sticks."""

GROUND_COLLECTIVE_FRACTION = 0.8
"""Ground collective as a fraction of the hover trim collective (thrust below the weight)."""
TRANSITION_S = 1.5
"""T_transition of the Hermite gain transitions (s)."""
YAW_RATE_FF_MAX_RADPS = 0.6
"""Largest ψ̇_fsm used as feed-forward (rad/s)."""


def tracking_time(gains: PidGains, h_s: float) -> float:
    """Back-calculation Tt: A&H's √(Ti Td) with derivative action, Ti / 2 without (never below h)."""
    if gains.ti_s == float("inf"):
        return 1.0
    tt = (gains.ti_s * gains.td_s) ** 0.5 if gains.td_s > 0.0 else 0.5 * gains.ti_s
    return max(tt, h_s)


def _gains_dict(g: PidGains) -> dict[str, float]:
    return {"kp": g.kp, "ti_s": g.ti_s, "td_s": g.td_s, "kd": g.kd}


def speed_set_name(speed_mps: float) -> str:
    """``forward@V``: the forward set designed at V m/s."""
    return f"{FORWARD_SET}@{speed_mps:g}"


def gains_document(
    model: AxisModel,
    trim: dict[str, float | dict[str, float]],
    ground: dict[str, float],
    h_s: float,
    g_mps2: float,
    forward_models: dict[float, AxisModel],
    specs: dict[str, LoopSpec] = SPECS,
) -> dict:
    """The content of ``data/gains.yaml``: every gain set designed from ``model`` (hover) and
    ``specs``; the forward set from ``specs["forward"]`` on each of ``forward_models`` (speed → model),
    scheduled on speed."""
    sets = {name: design_set(model, spec) for name, spec in specs.items() if name != FORWARD_SET}
    for speed, forward_model in forward_models.items():
        sets[speed_set_name(speed)] = design_set(forward_model, specs[FORWARD_SET])
    hover = sets["hover"]
    return {
        "sample_time_s": h_s,
        "gravity_m_s2": g_mps2,
        "transition_s": TRANSITION_S,
        "yaw_rate_ff_max_radps": YAW_RATE_FF_MAX_RADPS,
        "modes": dict(MODE_SETS),
        "trim": trim,
        "ground": ground,
        "limits": {
            loop: {"u_min": lo, "u_max": hi, "tt_s": tracking_time(hover[loop], h_s)}
            for loop, (lo, hi) in OUTPUT_RANGES.items()
        },
        "sets": {name: {loop: _gains_dict(g) for loop, g in gains.items()} for name, gains in sets.items()},
        "speed_schedules": {
            FORWARD_SET: [{"speed_mps": speed, "set": speed_set_name(speed)} for speed in forward_models],
        },
        "design": {
            "model": dataclasses.asdict(model),
            "forward_models": {
                speed_set_name(speed): dataclasses.asdict(m) for speed, m in forward_models.items()
            },
            "specs": {name: dataclasses.asdict(spec) for name, spec in specs.items()},
        },
    }


def axis_model(a: np.ndarray, b: np.ndarray, gov_kp: float, gov_ti_s: float) -> AxisModel:
    """Per-axis coefficients from a linearisation (A, B in the plant's state order, the five δ;
    rotor speed held by the governor).

    Roll/pitch: the steady body rate per unit cyclic of the (rate, flap) pair, −(A_sub⁻¹ B_sub)_rate
    (the fast rotor–fuselage dynamics settled, the slow rigid-body motion frozen). Heave: Z_w and
    Z_col read directly. Yaw: N_r, N_ped. Speed: X_u.
    """

    def steady_rate(rate, flap, stick):
        idx = [rate, flap]
        sub = a[np.ix_(idx, idx)]
        return float(-np.linalg.solve(sub, b[idx, stick])[0])

    return AxisModel(
        k_roll_radps=steady_rate(P, B1, 2),
        k_pitch_radps=steady_rate(Q, A1, 1),
        z_w_per_s=float(a[W, W]),
        k_col_mps2=float(-b[W, 0]),
        n_r_per_s=float(a[R, R]),
        n_ped_radps2=float(b[R, 3]),
        gov_kp=gov_kp,
        gov_ti_s=gov_ti_s,
        x_u_per_s=float(a[U, U]),
    )


def collective_to_pedal(b_open: np.ndarray, i_rot_kg_m2: float, i_zz_kg_m2: float) -> float:
    """δ_ped per unit δ_col that cancels the yaw torque of a collective change (§4: torque coupling).

    The fuselage feels −Q_e (Eq. 1, ṙ): once the governor has matched the engine to the rotor,
    ΔQ_e = ΔQ_mr = −I_rot ∂Ω̇/∂δ_col (B without governor), so ṙ changes by I_rot ∂Ω̇/∂δ_col / I_zz
    per unit collective, and the pedal that cancels it is minus that over N_ped.
    """
    return float(-(i_rot_kg_m2 / i_zz_kg_m2) * b_open[OMEGA, 0] / b_open[R, 3])


def design_document(params_path: str | Path | None = None) -> dict:
    """A gains file designed for the vehicle of ``params_path`` (None: the packaged X-Cell, whose
    design is ``data/gains.yaml``): hover trim, linearisation, design, and the forward set's
    level-flight trims and linearisations at ``FORWARD_SPEEDS_MPS``."""
    from smoothflight.plant import params as prm
    from smoothflight.plant.trim import linearise, trim, trim_sweep

    vehicle = prm.load_params(params_path)
    params = prm.to_array(vehicle)
    point = trim(0.0, params)
    closed = linearise(point, params, governor=True)
    open_ = linearise(point, params, governor=False)
    # S1's governor: throttle fraction = 0.01 (Ω_c − Ω) + 0.02 ∫; δ_t = 2 · fraction − 1.
    gov_kp = 2.0 * vehicle.governor_kp_s_per_rad
    gov_ti_s = vehicle.governor_kp_s_per_rad / vehicle.governor_ki_per_rad
    model = axis_model(closed.A, closed.B, gov_kp, gov_ti_s)
    forward_models = {}
    for level in trim_sweep(FORWARD_SPEEDS_MPS, params):
        lin = linearise(level, params, governor=True)
        forward_models[float(level.speed_mps)] = axis_model(lin.A, lin.B, gov_kp, gov_ti_s)
    c = point.controls
    sticks = {"col": c[0], "lon": c[1], "lat": c[2], "ped": c[3], "t": 2.0 * point.throttle - 1.0}
    trim_doc: dict[str, float | dict[str, float]] = {
        "sticks": {k: float(v) for k, v in sticks.items()},
        "phi_rad": point.phi_rad,
        "theta_rad": point.theta_rad,
        "omega_radps": vehicle.mr_nominal_speed_rad_s,
        "ped_per_col": collective_to_pedal(
            open_.B, vehicle.rotor_inertia_kg_m2, vehicle.inertia_zz_full_kg_m2
        ),
    }
    # On the ground: a collective just short of lift-off (so takeoff does not wait for the climb
    # integrator), cyclic centred, and the pedal the collective feed-forward asks for there (so the
    # yaw loop tracks it with no bias); the trim throttle.
    col_ground = GROUND_COLLECTIVE_FRACTION * float(c[0])
    ped_ground = float(c[3]) + cast(float, trim_doc["ped_per_col"]) * (col_ground - float(c[0]))
    ground = {"col": col_ground, "lon": 0.0, "lat": 0.0, "ped": ped_ground, "t": sticks["t"]}
    return gains_document(model, trim_doc, ground, 0.02, vehicle.gravity_m_s2, forward_models)


HEADER = """\
# Autopilot gains (smoothflight.control). GENERATED by `smoothflight design`
# from the plant's hover and level-flight trims and linearisations; edit the design specs in
# control/design.py and regenerate rather than editing numbers here. Units: gains in output unit
# per input unit (sticks normalised to [-1, 1]), times in s, Ti = .inf means no integral action.
# docs/control.md.
"""


def gains_yaml(document: dict) -> str:
    """The text of a gains file holding ``document`` (:func:`design_document`)."""
    import yaml

    return HEADER + yaml.safe_dump(document, sort_keys=False)
