"""``smoothflight view`` and ``fly --view`` on the command line: pages written, bad input refused
in one line with exit 2 and no page."""

from __future__ import annotations

import re

import pytest

from smoothflight.cli.main import main
from smoothflight.cli.view_cmd import default_page, labels
from smoothflight.sim.log import write_log
from tests.view.logs import made_log


@pytest.fixture
def log_file(tmp_path):
    path = tmp_path / "made.csv"
    write_log(made_log(300), path)
    return path


def _refused(capsys, argv, *words):
    code = main(argv)
    err = capsys.readouterr().err
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err
    for word in words:
        assert word in lines[0]
    return lines[0]


def test_view_writes_one_page_beside_the_log_and_says_the_mission_was_not_found(log_file, capsys):
    assert main(["view", str(log_file)]) == 0
    page = log_file.with_suffix(".html")
    assert capsys.readouterr().out.strip() == f"wrote {page} (1 log)"
    text = page.read_text()
    # plotly.js inlined: the page works offline.
    assert text.startswith("<!DOCTYPE html>") and not re.search(r"<script [^>]*src=", text)
    assert "mission file /nonexistent/made.yaml not found or not a mission" in text


def test_an_unreadable_log_among_several_leaves_no_page(log_file, tmp_path, capsys):
    junk = tmp_path / "junk.csv"
    junk.write_text("not a log\n")
    out = tmp_path / "both.html"
    _refused(capsys, ["view", str(log_file), str(junk), "--out", str(out)], "junk.csv", "line 1")
    assert not out.exists()


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["missing.npz"], ("missing.npz", "cannot be read")),
        (["made.txt"], ("made.txt", "must end in .csv, .npz, .tlog")),
        (["made.csv", "--out", "page.png"], ("--out", "must end in .html")),
        (["made.csv", "--out", "nofolder/page.html"], ("nofolder", "does not exist")),
    ],
)
def test_bad_input_is_one_line_and_exit_2(log_file, tmp_path, capsys, monkeypatch, args, words):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "made.txt").write_text("x")
    before = set(tmp_path.iterdir())
    _refused(capsys, ["view", *args], *words)
    assert set(tmp_path.iterdir()) == before


def test_fly_refuses_a_view_page_that_is_not_html_before_flying(tmp_path, capsys):
    _refused(capsys, ["fly", "examples/line-5.yaml", "--view", str(tmp_path / "a.png")], "--view", ".html")


def test_default_page_and_labels():
    assert str(default_page(["a/b.csv"])) == "a/b.html"
    assert str(default_page(["a/b.csv", "c/d.npz"])) == "a/view.html"
    assert labels(["a/x.csv", "b/x.csv", "c/y.tlog"]) == ["a/x.csv", "b/x.csv", "y"]
    assert labels(["out/f.csv", "out/f.tlog", "g.npz"]) == ["f.csv", "f.tlog", "g"]


def test_a_log_without_samples_or_with_an_unknown_mode_is_refused_naming_it(tmp_path, capsys):
    from smoothflight.sim.log import INDEX, FlightLog

    log = made_log(30)
    empty = tmp_path / "empty.csv"
    write_log(FlightLog(log.data[:0], log.meta), empty)
    _refused(capsys, ["view", str(empty)], "empty.csv", "no samples")
    data = log.data.copy()
    data[5, INDEX["m0"]] = 42.0
    odd = tmp_path / "odd.npz"
    write_log(FlightLog(data, log.meta), odd)
    _refused(capsys, ["view", str(odd)], "odd.npz", "42")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["empty.csv", "odd.npz"]
