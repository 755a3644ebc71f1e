"""Gain design: each closed-form rule puts the closed-loop poles where its spec says (the checks of
correctness); plus a sync check that the shipped gains file is what the design regenerates."""

from __future__ import annotations

from importlib import resources

import numpy as np
import pytest
import yaml

from smoothflight.control.design import (
    attitude_pd,
    design_document,
    first_order_pi,
    integrator_pi,
    yaw_pid,
)


def test_attitude_pd_gives_one_pole_at_minus_omega():
    # φ̇ = K δ, δ = Kp(φr − φ) − Kp Td φ̇ ⇒ (1 + K Kp Td) φ̇ = K Kp (φr − φ): pole −K Kp / (1 + K Kp Td).
    k, omega, rho = 3.37, 3.0, 0.45
    g = attitude_pd(k, omega, rho)
    assert k * g.kp / (1 + k * g.kp * g.td_s) == pytest.approx(omega)
    assert k * g.kp * g.td_s == pytest.approx(rho)


def test_pi_rules_place_the_poles():
    g = integrator_pi(1.2, 0.8)
    poles = np.roots([1.0, g.kp, g.kp / g.ti_s])
    assert np.sort_complex(poles) == pytest.approx(np.sort_complex(np.roots([1, 2 * 0.8 * 1.2, 1.44])))
    z_w, k_col = -0.81, 24.1
    g = first_order_pi(k_col, z_w, 2.5, 0.8)
    poles = np.roots([1.0, -z_w + k_col * g.kp, k_col * g.kp / g.ti_s])
    assert np.sort_complex(poles) == pytest.approx(np.sort_complex(np.roots([1, 4.0, 6.25])))


def test_yaw_pid_places_three_poles():
    n_ped, n_r, omega, zeta, omega_i = 51.8, -0.99, 5.0, 0.8, 0.5
    g = yaw_pid(n_ped, n_r, omega, zeta, omega_i)
    poles = np.roots([1.0, -n_r + n_ped * g.kp * g.td_s, n_ped * g.kp, n_ped * g.kp / g.ti_s])
    wanted = np.roots(np.polymul([1, 2 * zeta * omega, omega**2], [1, omega_i]))
    assert np.sort_complex(poles) == pytest.approx(np.sort_complex(wanted))


def flatten(tree, prefix=""):
    if isinstance(tree, dict):
        for key, value in tree.items():
            yield from flatten(value, f"{prefix}{key}.")
    else:
        yield prefix, tree


def test_sync_shipped_gains_file_matches_the_design():
    """A sync check, not a check of correctness: it detects a design or plant change that
    data/gains.yaml was not regenerated for; the pole-placement tests above check the rules.
    Equal to 1e-6 relative: the plant's trim is a numerical solve, so the last digits may move."""
    shipped = dict(
        flatten(yaml.safe_load(resources.files("smoothflight").joinpath("data", "gains.yaml").read_text()))
    )
    regenerated = dict(flatten(yaml.safe_load(yaml.safe_dump(design_document(), sort_keys=False))))
    assert regenerated.keys() == shipped.keys()
    for key, value in shipped.items():
        if isinstance(value, float):
            assert regenerated[key] == pytest.approx(value, rel=1e-6, abs=1e-9), key
        else:
            assert regenerated[key] == value, key


def test_the_velocity_pi_places_the_poles_with_the_drag_damping():
    x_u = -0.21
    g = first_order_pi(1.0, x_u, 1.0, 0.8)
    poles = np.roots([1.0, -x_u + g.kp, g.kp / g.ti_s])
    assert np.sort_complex(poles) == pytest.approx(np.sort_complex(np.roots([1, 1.6, 1.0])))


@pytest.mark.parametrize("speed", [5.0, 14.5])
def test_each_forward_set_places_its_poles_on_the_linearisation_at_its_speed(speed):
    from smoothflight.plant import params as prm
    from smoothflight.plant import state as st
    from smoothflight.plant.trim import linearise, trim

    shipped = yaml.safe_load(resources.files("smoothflight").joinpath("data", "gains.yaml").read_text())
    params = prm.to_array(prm.load_params())
    lin = linearise(trim(speed, params), params, governor=True)
    z_w, k_col, n_r, n_ped = lin.A[st.W, st.W], -lin.B[st.W, 0], lin.A[st.R, st.R], lin.B[st.R, 3]
    spec = shipped["design"]["specs"]["forward"]
    gains = shipped["sets"][f"forward@{speed:g}"]
    climb = gains["climb"]
    kp, ti = climb["kp"], climb["ti_s"]
    climb_poles = np.sort_complex(np.roots([1.0, -z_w + k_col * kp, k_col * kp / ti]))
    omega, zeta = spec["omega_climb"], spec["zeta_climb"]
    assert climb_poles == pytest.approx(np.sort_complex(np.roots([1, 2 * zeta * omega, omega**2])), rel=1e-6)
    yaw = gains["yaw"]
    kp, ti, td = yaw["kp"], yaw["ti_s"], yaw["td_s"]
    poles = np.roots([1.0, -n_r + n_ped * kp * td, n_ped * kp, n_ped * kp / ti])
    omega, zeta = spec["omega_yaw"], spec["zeta_yaw"]
    wanted = np.roots(np.polymul([1, 2 * zeta * omega, omega**2], [1, spec["omega_yaw_i"]]))
    assert np.sort_complex(poles) == pytest.approx(np.sort_complex(wanted), rel=1e-6)
    # The hover set on the same model misses the spec: at speed the heave damping has grown.
    hover = shipped["sets"]["hover"]["climb"]
    hover_poles = np.roots([1.0, -z_w + k_col * hover["kp"], k_col * hover["kp"] / hover["ti_s"]])
    assert np.abs(np.sort_complex(hover_poles) - climb_poles).max() > 0.1
