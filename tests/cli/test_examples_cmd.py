"""``smoothflight examples``: the list, and ``--copy DIR`` that never overwrites a file."""

from __future__ import annotations

import pytest

from smoothflight.cli.main import main
from smoothflight.example_missions import example, example_names


def test_the_list_names_every_example_with_its_description(capsys):
    assert main(["examples"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == len(example_names()) + 1
    hover = next(line for line in lines if line.startswith("hover "))
    assert hover.split(None, 1)[1] == "Take off, hover 30 s at 10 m, land: the vertical segments only."
    assert lines[-1] == f"files in {example('hover').parent}"


def test_copy_writes_every_example_byte_for_byte_into_a_new_folder(tmp_path, capsys):
    target = tmp_path / "mine"
    assert main(["examples", "--copy", str(target)]) == 0
    assert sorted(p.name for p in target.iterdir()) == sorted(f"{n}.yaml" for n in example_names())
    for name in example_names():
        assert (target / f"{name}.yaml").read_bytes() == example(name).read_bytes()
    assert capsys.readouterr().out == f"copied {len(example_names())} example missions to {target}\n"


def test_copy_refuses_to_overwrite_and_then_writes_nothing(tmp_path, capsys):
    (tmp_path / "square-30.yaml").write_text("my own square\n")
    assert main(["examples", "--copy", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert f"{tmp_path / 'square-30.yaml'}: already exists" in err
    assert [p.name for p in tmp_path.iterdir()] == ["square-30.yaml"]
    assert (tmp_path / "square-30.yaml").read_text() == "my own square\n"


@pytest.mark.parametrize("where", ["file", "missing-parent"])
def test_copy_into_a_file_or_under_a_missing_folder_is_one_line(tmp_path, capsys, where):
    if where == "file":
        target = tmp_path / "plain"
        target.write_text("")
    else:
        target = tmp_path / "plain" / "deeper"
        (tmp_path / "plain").write_text("")
    assert main(["examples", "--copy", str(target)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and str(tmp_path / "plain") in err
