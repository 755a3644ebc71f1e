"""``fly --geojson``: the flown path joins the waypoints and the smooth path, in WGS-84."""

from __future__ import annotations

import json
from pathlib import Path

from smoothflight.cli.main import main
from smoothflight.formats import load_mission
from smoothflight.formats.geodesy import to_geodetic

PLAN = Path(__file__).parents[1] / "formats" / "fixtures" / "nulls_land.plan"


def test_fly_writes_the_flown_path_beside_the_plan_in_lon_lat_order(tmp_path, capsys):
    out = tmp_path / "flight.geojson"
    log = tmp_path / "flight.csv"
    assert main(["fly", str(PLAN), "--geojson", str(out), "--log", str(log)]) == 0
    features = json.loads(out.read_text())["features"]
    lines = {f["properties"]["name"]: f["geometry"]["coordinates"] for f in features
             if f["geometry"]["type"] == "LineString"}
    assert set(lines) == {"planned path", "flown path"}
    # The flown line's first point is the c.g. at the ground start: home, converted independently.
    home = load_mission(PLAN).home
    lat, lon, _ = to_geodetic(home, 0.0, 0.0, 0.0)
    first_lon, first_lat = lines["flown path"][0][:2]
    assert abs(first_lon - float(lon)) < 1e-6 and abs(first_lat - float(lat)) < 1e-6


def test_fly_geojson_without_a_home_is_refused_before_flying(tmp_path, capsys):
    out = tmp_path / "flight.geojson"
    mission = Path(__file__).parents[2] / "examples" / "hover.yaml"
    assert main(["fly", str(mission), "--geojson", str(out)]) == 2
    assert "GeoJSON needs a geodetic home" in capsys.readouterr().err
    assert not out.exists()
