"""Every output file is written atomically. A write interrupted at any point leaves no
file (or the old one, whole), an operating-system failure is one OutputError naming the file, and
no module of the package writes a file any other way."""

from __future__ import annotations

import ast
import errno
import os
from pathlib import Path

import pytest

from smoothflight import atomic
from smoothflight.atomic import atomic_open, atomic_save, atomic_write_text, output_folder
from smoothflight.cli.main import main
from smoothflight.errors import OutputError, SmoothflightError

PACKAGE = Path(atomic.__file__).parent
HOP = """name: hop
waypoints:
  - {x: 0, y: 0, alt: 0, v: 0}
  - {x: 0, y: 0, alt: 2, v: 0}
  - {x: 4, y: 0, alt: 2, v: 1}
  - {x: 8, y: 0, alt: 2, v: 0}
  - {x: 8, y: 0, alt: 0, v: 0}
"""
"""A mission of a few seconds, so that each command's run is short."""
OLD = "old content, complete\n"
NEW = "new content\n" * 1000


def _leftovers(folder: Path) -> list[str]:
    """Temporary files atomic_open names '.<target>.<random>.tmp'."""
    return sorted(p.name for p in folder.iterdir() if p.name.startswith(".") and p.name.endswith(".tmp"))


class Interrupt(Exception):
    """Stands for anything that stops a writer half-way."""


@pytest.mark.parametrize("old", [None, OLD], ids=["new-file", "existing-file"])
@pytest.mark.parametrize("stop", [Interrupt, KeyboardInterrupt], ids=["exception", "ctrl-c"])
def test_a_write_stopped_half_way_leaves_the_old_state(tmp_path, old, stop):
    target = tmp_path / "out.txt"
    if old is not None:
        target.write_text(old)
    with pytest.raises(stop), atomic_open(target) as handle:
        handle.write(NEW[: len(NEW) // 2])
        handle.flush()
        # Half written: the target is still what it was.
        assert (target.read_text() if target.exists() else None) == old
        raise stop()
    assert (target.read_text() if target.exists() else None) == old
    assert _leftovers(tmp_path) == []


def test_a_complete_write_replaces_the_file_whole(tmp_path):
    target = tmp_path / "out.txt"
    atomic_write_text(target, NEW)
    assert target.read_text() == NEW
    atomic_write_text(target, OLD)
    assert target.read_text() == OLD
    assert _leftovers(target.parent) == []


def test_a_binary_writer_that_fails_leaves_nothing(tmp_path):
    target = tmp_path / "figure.png"

    def writer(handle) -> None:
        handle.write(b"\x89PNG\r\n\x1a\n" + bytes(4096))
        raise Interrupt()

    with pytest.raises(Interrupt):
        atomic_save(target, writer)
    assert list(tmp_path.iterdir()) == []
    atomic_save(target, lambda handle: handle.write(b"whole"))
    assert target.read_bytes() == b"whole"


def test_permissions_are_those_of_a_file_written_in_place(tmp_path):
    """mkstemp makes 0o600 files; the result must look like an ordinary new file, and an
    existing file must keep its mode."""
    reference = tmp_path / "reference.txt"
    with open(reference, "w") as handle:
        handle.write(OLD)
    target = tmp_path / "out.txt"
    atomic_write_text(target, NEW)
    assert target.stat().st_mode == reference.stat().st_mode
    target.chmod(0o640)
    atomic_write_text(target, OLD)
    assert target.stat().st_mode & 0o777 == 0o640


def _no_space(*_args) -> None:
    raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))


def test_a_full_disk_is_an_output_error_and_keeps_the_old_file(tmp_path, monkeypatch):
    target = tmp_path / "out.txt"
    target.write_text(OLD)
    monkeypatch.setattr(atomic.os, "fsync", _no_space)
    with pytest.raises(OutputError) as caught:
        atomic_write_text(target, NEW)
    assert str(caught.value) == f"{target}: cannot write: {os.strerror(errno.ENOSPC)}"
    assert target.read_text() == OLD
    assert _leftovers(tmp_path) == []


@pytest.mark.parametrize("case", ["parent-is-a-file", "target-is-a-folder"])
def test_an_unwritable_path_is_an_output_error(tmp_path, case):
    if case == "parent-is-a-file":
        (tmp_path / "file").write_text(OLD)
        target = tmp_path / "file" / "out.txt"
        reasons = {f"the folder {tmp_path / 'file'} is not a folder"}
    else:
        target = tmp_path / "folder"
        target.mkdir()
        reasons = {os.strerror(errno.EISDIR)}
    with pytest.raises(OutputError) as caught:
        atomic_write_text(target, NEW)
    assert caught.value.path == str(target)
    assert caught.value.reason in {f"cannot write: {reason}" for reason in reasons}
    assert str(caught.value) == f"{target}: {caught.value.reason}"
    assert isinstance(caught.value, SmoothflightError)
    assert _leftovers(tmp_path) == []


COMMAND_OUTPUTS = {
    "plan --plot": ("plan.png", lambda mission, out: ["plan", mission, "--plot", out]),
    "plan --geojson": ("plan.geojson", lambda mission, out: ["plan", mission, "--geojson", out]),
    "render --csv": ("render.csv", lambda mission, out: ["render", mission, "--csv", out]),
    "render --plot": ("render.png", lambda mission, out: ["render", mission, "--plot", out]),
    "convert": ("converted.json", lambda mission, out: ["convert", mission, out]),
}
"""One output of each command that writes files."""


def _command(name: str, tmp_path: Path) -> tuple[list[str], Path]:
    mission = tmp_path / "hop.yaml"
    mission.write_text(HOP)
    if name == "plan --geojson":
        # GeoJSON is geodetic: the mission placed at a home first.
        local, mission = mission, tmp_path / "hop.plan"
        assert main(["convert", str(local), str(mission), "--home=47.397742,8.545594,488"]) == 0
    file_name, argv = COMMAND_OUTPUTS[name]
    target = tmp_path / "out" / file_name
    return argv(str(mission), str(target)), target


@pytest.mark.parametrize("name", sorted(COMMAND_OUTPUTS))
def test_each_command_writes_its_output_whole_and_keeps_the_old_one_when_stopped(
    tmp_path, monkeypatch, capsys, name
):
    """The command runs to the moment its file is complete but not yet in place, and is stopped
    there by Ctrl-C, then by a full disk: the old file stays, whole; then it runs free."""
    argv, target = _command(name, tmp_path)
    capsys.readouterr()
    target.parent.mkdir()
    target.write_text(OLD)
    real_fsync = os.fsync

    def ctrl_c(_fd) -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr(atomic.os, "fsync", ctrl_c)
    assert main(argv) == 130
    monkeypatch.setattr(atomic.os, "fsync", _no_space)
    assert main(argv) == 2
    err = capsys.readouterr().err.splitlines()
    assert err[0].endswith(": interrupted")
    assert err[1].endswith(f"error: {target}: cannot write: {os.strerror(errno.ENOSPC)}")
    assert target.read_text() == OLD
    assert _leftovers(target.parent) == []
    monkeypatch.setattr(atomic.os, "fsync", real_fsync)
    assert main(argv) == 0
    assert target.read_bytes() != OLD.encode() and target.stat().st_size > 0
    assert _leftovers(target.parent) == []


def test_an_output_path_that_is_a_folder_is_one_line_and_exit_2(tmp_path, capsys):
    folder = tmp_path / "figure.png"
    folder.mkdir()
    mission = tmp_path / "hop.yaml"
    mission.write_text(HOP)
    assert main(["plan", str(mission), "--plot", str(folder)]) == 2
    err = capsys.readouterr().err
    assert err == f"smoothflight plan: error: {folder}: cannot write: {os.strerror(errno.EISDIR)}\n"


WRITE_MODES = set("wax+")
STREAM_NAMES = {"handle", "buffer", "stream"}
"""What a writer hands savefig/np.save: the handle atomic_open gives, or an in-memory buffer."""


def _is_write_mode(node: ast.expr) -> bool:
    if not (isinstance(node, ast.Constant) and isinstance(node.value, str) and node.value):
        return False
    return set(node.value) <= set("rwxabt+") and bool(WRITE_MODES & set(node.value))


def _direct_writes(tree: ast.AST) -> list[int]:
    """Lines that write a file other than through smoothflight.atomic."""
    lines = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.Call):
            continue
        func = node.func
        name = func.attr if isinstance(func, ast.Attribute) else getattr(func, "id", "")
        owner = getattr(func.value, "id", "") if isinstance(func, ast.Attribute) else ""
        if name in ("write_text", "write_bytes", "to_csv") or (owner == "shutil" and "copy" in name):
            lines.append(node.lineno)
        elif name == "open":
            # open(path, mode) or path.open(mode): any short constant made of mode letters.
            modes = [*node.args[:2], *(k.value for k in node.keywords if k.arg == "mode")]
            if any(_is_write_mode(mode) for mode in modes):
                lines.append(node.lineno)
        elif name in ("savefig", "save", "savez", "savez_compressed", "savetxt") and node.args:
            first = node.args[0]
            if not (isinstance(first, ast.Name) and first.id in STREAM_NAMES):
                lines.append(node.lineno)
    return lines


def test_no_module_writes_a_file_except_through_atomic():
    offenders = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        if path.name == "atomic.py":
            continue
        lines = _direct_writes(ast.parse(path.read_text(encoding="utf-8")))
        if lines:
            offenders[str(path.relative_to(PACKAGE))] = lines
    assert offenders == {}


def test_the_scan_finds_direct_writes():
    """The scanner of the test above flags each way of writing a file it knows."""
    source = "\n".join(
        [
            "Path(p).write_text(t)",
            "open(p, 'w')",
            "path.open(mode='ab')",
            "figure.savefig('out.png')",
            "np.savez(p, a=1)",
            "shutil.copy2(a, b)",
            "x.copy()",
            "open(p)",
            "figure.savefig(handle)",
            "np.savetxt(buffer, x)",
        ]
    )
    assert _direct_writes(ast.parse(source)) == [1, 2, 3, 4, 5, 6]


@pytest.mark.parametrize("depth", [1, 2], ids=["missing-folder", "missing-parent-of-folder"])
def test_a_missing_folder_is_refused_and_not_created(tmp_path, depth):
    folder = tmp_path.joinpath(*["missing"] * depth)
    target = folder / "out.txt"
    with pytest.raises(OutputError) as caught:
        atomic_write_text(target, NEW)
    assert str(caught.value) == f"{target}: cannot write: the folder {folder} does not exist"
    assert list(tmp_path.iterdir()) == []


def test_an_output_folder_is_made_only_inside_one_that_exists(tmp_path):
    made = output_folder(tmp_path / "made")
    assert made.is_dir()
    assert output_folder(made) == made  # an existing folder is kept
    with pytest.raises(OutputError) as caught:
        output_folder(tmp_path / "missing" / "made")
    assert str(caught.value) == (
        f"{tmp_path / 'missing' / 'made'}: cannot write: the folder {tmp_path / 'missing'} does not exist"
    )
    assert sorted(p.name for p in tmp_path.iterdir()) == ["made"]


MISSING_FOLDER_OUTPUTS = {
    "plan --plot": lambda mission, out: ["plan", mission, "--plot", out("plan.png")],
    "plan --geojson": lambda mission, out: ["plan", mission, "--geojson", out("plan.geojson")],
    "render --csv": lambda mission, out: ["render", mission, "--csv", out("render.csv")],
    "render --plot": lambda mission, out: ["render", mission, "--plot", out("render.png")],
    "convert": lambda mission, out: ["convert", mission, out("converted.json")],
    "fly --log": lambda mission, out: ["fly", mission, "--log", out("flight.csv")],
    "fly --plot": lambda mission, out: ["fly", mission, "--plot", out("flight.png")],
    "fly --geojson": lambda mission, out: ["fly", mission, "--geojson", out("flight.geojson")],
    "campaign --out": lambda mission, out: [
        "campaign", "--suite", "quick", "--workers", "1", "--out", out("campaign")
    ],
}
"""Every output option of the command line, pointed into a folder that does not exist."""


@pytest.mark.parametrize("name", sorted(MISSING_FOLDER_OUTPUTS))
def test_every_output_into_a_missing_folder_is_one_line_exit_2_and_creates_nothing(tmp_path, capsys, name):
    mission = tmp_path / "hop.plan"
    (tmp_path / "hop.yaml").write_text(HOP)
    assert main(["convert", str(tmp_path / "hop.yaml"), str(mission), "--home=47.397742,8.545594,488"]) == 0
    capsys.readouterr()
    before = sorted(tmp_path.iterdir())
    missing = tmp_path / "no" / "such"
    argv = MISSING_FOLDER_OUTPUTS[name](str(mission), lambda file_name: str(missing / file_name))
    assert main(argv) == 2
    captured = capsys.readouterr()
    target = argv[-1]
    folder = Path(target).parent
    reason = f"cannot write: the folder {folder} does not exist"
    assert captured.err == f"smoothflight {argv[0]}: error: {target}: {reason}\n"
    assert captured.out == ""
    assert sorted(tmp_path.iterdir()) == before
