"""``import smoothflight as sf``: the API gives what the layers below give, refuses in the
project's errors (naming settings, not flags), and importing it loads no numerical library."""

from __future__ import annotations

import importlib
import subprocess
import sys

import numpy as np
import pytest

import smoothflight as sf
from smoothflight.api import ApiError
from smoothflight.errors import SmoothflightError
from smoothflight.experiments import flight
from smoothflight.experiments.scenarios import SUITES
from smoothflight.formats import load_mission
from smoothflight.plant.params import load_params, to_array
from smoothflight.plant.trim import trim as plant_trim
from smoothflight.sim.configurations import configuration
from smoothflight.sim.loop import SimSettings
from smoothflight.sim.loop import fly as sim_fly
from smoothflight.trajectory.build import build_plan
from smoothflight.trajectory.plan import PlanOptions, PositionMode, SpeedMode
from tests.experiments.doubles import synthetic_run

SUBPACKAGES = (
    "bench", "cli", "control", "estimation", "experiments", "formats", "fsm", "plant", "sensors", "sim",
    "trajectory",
)


def test_importing_the_package_loads_neither_numpy_nor_numba():
    code = (
        "import sys, smoothflight as sf\n"
        "sf.example('hover')\n"
        "print('numpy' in sys.modules, 'numba' in sys.modules)"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    assert result.stdout.split() == ["False", "False"]


def test_every_name_the_package_and_each_subpackage_exports_resolves():
    assert all(getattr(sf, name) is not None for name in sf.__all__)
    for name in SUBPACKAGES:
        package = importlib.import_module(f"smoothflight.{name}")
        assert isinstance(package.__all__, list) and package.__all__, name
        for member in package.__all__:
            has = hasattr(package, member) or importlib.util.find_spec(f"smoothflight.{name}.{member}")
            assert has, f"smoothflight.{name}.{member}"


def test_plan_names_the_smoothing_as_the_command_line_does():
    mission = sf.load_mission(sf.example("square-30"))
    assert sf.plan(mission).options == PlanOptions(PositionMode.CARDINAL, 0.5, "extrapolate", SpeedMode.RAMP)
    assert sf.plan(mission, position="linear", speed="step").options.position is PositionMode.LINEAR
    assert sf.plan(mission, position="cardinal", alpha=0.3).options.alpha == 0.3
    assert sf.plan(sf.example("square-30")) == build_plan(load_mission(sf.example("square-30")))


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: sf.plan(sf.example("hover"), position="spline"), "position: unknown value 'spline'"),
        (lambda: sf.plan(sf.example("hover"), position="linear", alpha=0.3), "alpha: a tension is for"),
        (lambda: sf.plan(sf.example("hover"), speed="fast"), "speed: unknown value 'fast'"),
        (lambda: sf.plan(sf.example("hover"), ends="loose"), "ends: unknown value 'loose'"),
        (lambda: sf.fly(sf.example("hover"), config="zz"), "unknown configuration 'zz'"),
        (lambda: sf.fly(sf.example("hover"), estimator="ukf"), "estimator: unknown estimator 'ukf'"),
        (lambda: sf.fly(sf.example("hover"), wind=-1.0), "wind: must be a finite speed >= 0"),
        (lambda: sf.campaign(suite="full"), "unknown suite 'full'"),
        (lambda: sf.campaign(workers=0), "workers: must be at least 1"),
        (lambda: sf.fly(sf.example("hover"), variant="papers"), "variant: unknown variant 'papers'"),
        (lambda: sf.campaign(variant="x"), "variant: unknown variant 'x'"),
        (lambda: sf.trim(40.0), "speed must be within"),
    ],
)
def test_refusals_are_project_errors_that_speak_no_flags(call, message):
    with pytest.raises(SmoothflightError) as caught:
        call()
    assert message in str(caught.value) and "--" not in str(caught.value)


def test_a_plan_flown_under_another_configuration_is_refused():
    plan = sf.plan(sf.example("hover"), position="catmull-rom", speed="ramp")
    expected = "config: 'nn' flies straight lines, step speed; the plan has cardinal"
    with pytest.raises(ApiError, match=expected):
        sf.fly(plan, config="nn")


def test_fly_flies_the_papers_variant_as_the_simulator_does():
    from smoothflight.fsm import FsmConfig
    from smoothflight.fsm.variant import VARIANTS

    paper = VARIANTS["paper"]
    path = sf.example("line-5")
    plan = build_plan(load_mission(path), paper.plan_options(configuration("sr").options()))
    reference = sim_fly(plan, SimSettings(seed=1, fsm=paper.fsm_config(FsmConfig())))
    flight = sf.fly(path, config="sr", seed=1, variant="paper")
    assert np.array_equal(flight.log.data, reference.log.data) and flight.log.meta["variant"] == "paper"
    with pytest.raises(ApiError, match="variant: 'paper' takes off in-spline; the plan's takeoff is segment"):
        sf.fly(sf.plan(path), variant="paper")


def test_fly_gives_the_simulators_flight_bit_for_bit_from_a_plan_a_mission_or_a_path():
    path = sf.example("hover")
    reference = sim_fly(build_plan(load_mission(path), configuration("sr").options()), SimSettings(seed=3))
    mission = sf.load_mission(path)
    for what in (sf.plan(mission, position="catmull-rom", speed="ramp"), mission, path, str(path)):
        flight = sf.fly(what, config="sr", seed=3, wind=1.0)
        assert np.array_equal(flight.log.data, reference.log.data)
        assert flight.completed is reference.completed is True
    assert flight.states == reference.states and flight.duration_s == reference.duration_s
    assert isinstance(flight.log["x"], np.ndarray) and flight.log["t"][-1] == reference.duration_s
    errors = flight.metrics.E
    assert flight.metrics.position_error_m == pytest.approx(np.sqrt(errors["x"] ** 2 + errors["y"] ** 2
                                                                    + errors["z"] ** 2))


def test_trim_is_the_plants_trim_of_the_packaged_vehicle():
    point, reference = sf.trim(5.0), plant_trim(5.0, to_array(load_params()))
    assert np.array_equal(point.state, reference.state) and np.array_equal(point.controls, reference.controls)


def test_campaign_runs_the_suite_into_its_folder(tmp_path, monkeypatch):
    monkeypatch.setattr(flight, "run_one", synthetic_run)
    outcome = sf.campaign(suite="quick", out=tmp_path / "q", workers=1)
    quick = SUITES["quick"]
    assert [(k.scenario, k.config, k.seed) for k in outcome.keys] == [
        (s, c, 0) for s in quick.scenarios for c in quick.configs
    ]
    rows = (tmp_path / "q" / "metrics.csv").read_text().splitlines()
    assert rows[0] == "variant,scenario,config,seed,quantity,value"
    assert rows[1].startswith("smoothflight,line-3,nn,0,")


def test_montecarlo_flies_run_i_as_fly_flies_seed0_plus_i(tmp_path):
    outcome = sf.montecarlo(sf.example("hover"), runs=2, out=tmp_path / "mc", seed0=5, workers=1)
    assert [(r.run, r.seed) for r in outcome.results] == [(0, 5), (1, 6)]
    for result in outcome.results:
        flight = sf.fly(sf.example("hover"), config="sr", seed=result.seed)
        assert result.completed is flight.completed
        assert all(result.figures[f"E_{key}"] == value for key, value in flight.metrics.E.items())
    assert (tmp_path / "mc" / "runs.csv").read_text().count("\n") == 3
    with pytest.raises(sf.SmoothflightError, match="unknown level 'gale'"):
        sf.montecarlo(sf.example("hover"), runs=1, out=tmp_path / "x", turbulence="gale")
