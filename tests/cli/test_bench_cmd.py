"""``smoothflight bench``: which layers a request measures, and --markdown printing the page."""

from __future__ import annotations

import pytest

from smoothflight.bench import LAYERS, ON_REQUEST
from smoothflight.bench.page import markdown
from smoothflight.cli import bench_cmd
from smoothflight.cli.main import main


@pytest.fixture
def requests(monkeypatch):
    """Stands in for the measurements: records what each run asked for and returns fixed figures."""
    seen = []

    def run_all(only=(), everything=False):
        seen.append((tuple(only), everything))
        return {"machine_cores": 2, "closed_loop_rtf": 1200.0}

    monkeypatch.setattr(bench_cmd, "run_all", run_all)
    return seen


def test_markdown_measures_every_layer_and_prints_the_page(capsys, requests):
    assert main(["bench", "--markdown"]) == 0
    assert requests == [((), True)]
    assert capsys.readouterr().out == markdown({"machine_cores": 2, "closed_loop_rtf": 1200.0})


def test_plain_bench_leaves_the_on_request_layers_out_and_only_names_them(capsys, requests):
    assert main(["bench"]) == 0
    assert main(["bench", "--only", "campaign", "--only", "sim"]) == 0
    assert requests == [((), False), (("campaign", "sim"), False)]
    assert set(ON_REQUEST) <= set(LAYERS)


def test_json_and_markdown_together_are_refused_in_one_line(capsys, requests):
    with pytest.raises(SystemExit) as info:
        main(["bench", "--json", "--markdown"])
    assert info.value.code == 2
    assert requests == []
    assert "not allowed with argument" in capsys.readouterr().err


def test_the_on_request_layers_are_skipped_unless_asked(monkeypatch):
    from smoothflight import bench

    measured = []
    monkeypatch.setattr(bench.importlib, "import_module", lambda name: measured.append(name) or _Layer())
    bench.run_all()
    assert [name.rsplit(".", 1)[1] for name in measured] == [x for x in LAYERS if x not in ON_REQUEST]
    measured.clear()
    bench.run_all(everything=True)
    assert [name.rsplit(".", 1)[1] for name in measured] == list(LAYERS)


class _Layer:
    @staticmethod
    def measure() -> dict[str, float]:
        return {}
