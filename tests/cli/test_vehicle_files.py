"""Another vehicle without editing the package: params → ``trim`` → ``design`` → ``fly`` (and
``render``, ``campaign``) with ``--params`` and ``--gains``; a bad file refused in one line."""

from __future__ import annotations

import json
import re
from importlib import resources
from pathlib import Path

import numpy as np
import pytest
import yaml

from smoothflight.cli.main import main
from smoothflight.example_missions import example, examples_dir
from smoothflight.experiments import flight
from smoothflight.experiments.cache import run_fingerprint
from smoothflight.experiments.flight import RunSpec
from smoothflight.experiments.scenarios import load_scenario
from smoothflight.fsm import Mode
from smoothflight.sim.log import read_log
from smoothflight.sim.vehicle import Vehicle, load_vehicle
from tests.experiments.doubles import synthetic_run

HOVER = str(example("hover"))
MASS_KG = 8.2
"""The packaged X-Cell's mass_full_kg (S1 Table 15.1)."""


def packaged(name: str) -> str:
    return resources.files("smoothflight").joinpath("data", name).read_text(encoding="utf-8")


def heavier_vehicle(folder: Path) -> Path:
    """The packaged X-Cell file with a 10 % heavier airframe (nothing else changed)."""
    pattern = r"^mass_full_kg: \{value: 8\.2,"
    text, count = re.subn(pattern, "mass_full_kg: {value: 9.02,", packaged("xcell.yaml"), flags=re.M)
    assert count == 1
    path = folder / "heavy.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def trim_json(capsys, *extra: str) -> dict:
    assert main(["trim", "--speed", "0", "--json", *extra]) == 0
    return json.loads(capsys.readouterr().out)[0]


def test_a_heavier_vehicle_trims_designs_and_flies_from_its_own_files(tmp_path, capsys):
    heavy = heavier_vehicle(tmp_path)
    nominal, heavier = trim_json(capsys), trim_json(capsys, "--params", str(heavy))
    # Hover: thrust carries the weight (and the downwash on the fuselage, itself ∝ thrust).
    assert heavier["thrust_n"] / nominal["thrust_n"] == pytest.approx(1.1, rel=0.01)
    assert heavier["d_col"] > nominal["d_col"]

    gains = tmp_path / "heavy-gains.yaml"
    assert main(["design", "--params", str(heavy), "--out", str(gains)]) == 0
    assert capsys.readouterr().out == f"wrote {gains}\n"
    designed = yaml.safe_load(gains.read_text())
    assert designed["trim"]["sticks"]["col"] == pytest.approx(heavier["d_col"], rel=1e-9)
    shipped = yaml.safe_load(packaged("gains.yaml"))
    assert designed["trim"]["sticks"]["col"] != shipped["trim"]["sticks"]["col"]

    logs = {}
    for label, extra in (("packaged", []), ("heavy", ["--params", str(heavy), "--gains", str(gains)])):
        log = tmp_path / f"{label}.npz"
        code = main(["fly", HOVER, "--wind", "0", "--json", "--log", str(log), *extra])
        assert code == 0 and json.loads(capsys.readouterr().out)["completed"] is True
        logs[label] = read_log(log)
    # The heavier vehicle hovers on more collective: the flights differ where they should.
    hover_col = {label: log["d_col"][log["m0"] == int(Mode.HOVER)].mean() for label, log in logs.items()}
    assert hover_col["heavy"] > hover_col["packaged"]
    assert not np.array_equal(logs["heavy"].data, logs["packaged"].data)


def test_design_writes_only_where_out_says_and_prints_otherwise(tmp_path, capsys, monkeypatch):
    shipped = resources.files("smoothflight").joinpath("data", "gains.yaml")
    before = (Path(str(shipped)).stat().st_mtime_ns, shipped.read_bytes())
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as done:
        main(["design", "--help"])
    assert done.value.code == 0 and "--out GAINS.yaml" in capsys.readouterr().out
    assert main(["design"]) == 0
    printed = capsys.readouterr().out
    assert yaml.safe_load(printed).keys() == yaml.safe_load(packaged("gains.yaml")).keys()
    assert list(tmp_path.iterdir()) == []
    assert (Path(str(shipped)).stat().st_mtime_ns, shipped.read_bytes()) == before


def test_design_never_writes_into_an_installed_package(tmp_path, monkeypatch, capsys):
    from smoothflight.cli import design_cmd

    monkeypatch.setattr(design_cmd, "installed_package_dir", lambda: tmp_path)
    target = tmp_path / "data" / "gains.yaml"
    assert main(["design", "--out", str(target)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"{target}: is inside the installed package" in err
    assert not target.exists()


BAD_GAINS = {
    "no-sets": lambda text: re.sub(r"^sets:.*", "", text, flags=re.M | re.S),
    "negative-ts": lambda text: text.replace("sample_time_s: 0.02", "sample_time_s: -0.02"),
}


KINDS = ("missing-params", "bad-params", *BAD_GAINS)
CASES = [(c, k) for c in ("fly", "render", "campaign") for k in KINDS] + [
    ("design", "missing-params"), ("design", "bad-params")
]


@pytest.mark.parametrize(("command", "kind"), CASES)
def test_a_bad_vehicle_or_gains_file_is_one_line_and_no_output(tmp_path, capsys, command, kind):
    if kind == "missing-params":
        path, option = tmp_path / "nowhere.yaml", "--params"
    elif kind == "bad-params":
        path, option = tmp_path / "bad.yaml", "--params"
        text = packaged("xcell.yaml").replace("mass_full_kg: {value: 8.2,", "mass_full_kg: {value: x,")
        path.write_text(text)
    else:
        path, option = tmp_path / f"{kind}.yaml", "--gains"
        path.write_text(BAD_GAINS[kind](packaged("gains.yaml")))
    out = tmp_path / "out.yaml"
    argv = {
        "fly": ["fly", HOVER, "--log", str(tmp_path / "f.csv")],
        "render": ["render", HOVER, "--csv", str(tmp_path / "r.csv")],
        "design": ["design", "--out", str(out)],
        "campaign": ["campaign", "--suite", "quick", "--out", str(tmp_path / "c")],
    }[command]
    assert main([*argv, option, str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and str(path) in err and "Traceback" not in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ([path.name] if path.exists() else [])


def test_render_checks_the_vehicle_files_and_says_it_uses_neither(tmp_path, capsys):
    heavy = heavier_vehicle(tmp_path)
    assert main(["render", HOVER, "--params", str(heavy)]) == 0
    assert capsys.readouterr().out.splitlines()[-1].startswith("--params/--gains: read and valid; the render")


def test_campaign_flies_the_given_vehicle_and_caches_it_apart(tmp_path, capsys, monkeypatch):
    heavy = heavier_vehicle(tmp_path)
    masses = []

    def recording_run(spec: RunSpec):
        masses.append(spec.vehicle.params.mass_full_kg)
        return synthetic_run(spec)

    monkeypatch.setattr(flight, "run_one", recording_run)
    out = str(tmp_path / "c")
    assert main(["campaign", "--suite", "quick", "--out", out, "--workers", "1", "--params", str(heavy)]) == 0
    assert masses == [pytest.approx(1.1 * MASS_KG)] * 15
    scenario = load_scenario(examples_dir(), "line-3")
    vehicles = {"default": Vehicle(), "packaged": load_vehicle(), "heavy": load_vehicle(heavy)}
    fingerprints = {
        label: run_fingerprint(RunSpec(scenario, "sr", 0, vehicle=vehicle), "code")
        for label, vehicle in vehicles.items()
    }
    assert fingerprints["default"] == fingerprints["packaged"] != fingerprints["heavy"]
