"""``smoothflight examples``: list the packaged example missions, or copy them out for editing."""

from __future__ import annotations

import argparse
from pathlib import Path

from smoothflight.atomic import atomic_write_text, output_folder
from smoothflight.errors import OutputError
from smoothflight.example_missions import description, example, example_names


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "examples", help="list the example missions, or copy them out to edit",
        description="List the example missions shipped with smoothflight (name and what each flies). "
        "Any command that takes a mission file takes their paths; --copy DIR writes them into DIR "
        "(made if missing, in a folder that exists) for editing, refusing to overwrite a file already there.",
    )
    parser.add_argument("--copy", metavar="DIR", help="copy every example mission into DIR")
    parser.set_defaults(func=run)


def copy_examples(folder: Path) -> list[Path]:
    """Write every example into ``folder``; nothing is written if any of the files already exists."""
    names = example_names()
    targets = [folder / example(name).name for name in names]
    for target in targets:
        if target.exists() or target.is_symlink():
            raise OutputError(str(target), "already exists; examples --copy does not overwrite files")
    if folder.exists() and not folder.is_dir():
        raise OutputError(str(folder), "is not a directory")
    output_folder(folder)
    for name, target in zip(names, targets, strict=True):
        atomic_write_text(target, example(name).read_text(encoding="utf-8"))
    return targets


def run(args: argparse.Namespace) -> int:
    if args.copy is not None:
        targets = copy_examples(Path(args.copy))
        print(f"copied {len(targets)} example missions to {args.copy}")
        return 0
    names = example_names()
    width = max(len(name) for name in names)
    for name in names:
        print(f"{name:<{width}}  {description(name)}")
    print(f"files in {example(names[0]).parent}")
    return 0
