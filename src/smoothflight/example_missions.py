"""The example missions shipped inside the package (``smoothflight/examples/*.yaml``): the §7
scenarios, the §5 Table 1 circle and a hover. Read through ``importlib.resources``, so they are
found from a wheel as from a checkout."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from smoothflight.errors import UnknownNameError

SUFFIX = ".yaml"


def examples_dir() -> Path:
    """The folder of the packaged example missions."""
    return Path(str(resources.files("smoothflight").joinpath("examples")))


def example_names() -> tuple[str, ...]:
    """Every packaged example's name (its file name without ``.yaml``), sorted."""
    return tuple(sorted(p.name[: -len(SUFFIX)] for p in examples_dir().iterdir() if p.name.endswith(SUFFIX)))


def example(name: str) -> Path:
    """The path of the packaged example ``name`` (e.g. ``"square-30"``); UnknownNameError lists the names."""
    names = example_names()
    if name not in names:
        raise UnknownNameError("example mission", name, names)
    return examples_dir() / f"{name}{SUFFIX}"


def description(name: str) -> str:
    """The example's opening comment up to its first line ending a sentence, as one line."""
    words: list[str] = []
    for line in example(name).read_text(encoding="utf-8").splitlines():
        if not line.startswith("#"):
            break
        text = line.lstrip("#").strip()
        words.append(text)
        if text.endswith("."):
            break
    return " ".join(words)
