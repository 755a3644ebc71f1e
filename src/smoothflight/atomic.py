"""Atomic output: write to a temporary file beside the target, then rename over it, so an
interrupted run never leaves a half-written file and an old file is only replaced by a whole one.

Outputs go only into folders that exist: a mistyped folder is refused, as a missing input is,
rather than created wherever the path points."""

from __future__ import annotations

import contextlib
import errno
import os
import stat
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import IO

from smoothflight.errors import OutputError


def require_parent(target: Path) -> None:
    """Refuse an output ``target`` (file or folder) whose folder does not exist or is no folder."""
    folder = target.parent
    if not folder.is_dir():
        what = "is not a folder" if folder.exists() else "does not exist"
        raise OutputError(str(target), f"cannot write: the folder {folder} {what}")


def require_folder(path: str | Path) -> None:
    """Refuse an output file ``path`` whose folder does not exist (or is no folder), or that is a folder."""
    target = Path(path)
    require_parent(target)
    if target.is_dir():
        raise OutputError(str(target), f"cannot write: {os.strerror(errno.EISDIR)}")


def output_folder(path: str | Path) -> Path:
    """The output folder ``path``, created if it is new; its parent must exist, as a file's folder must."""
    folder = Path(path)
    require_parent(folder)
    try:
        folder.mkdir(exist_ok=True)
    except OSError as error:
        raise OutputError(str(folder), f"cannot write: {error.strerror or error}") from None
    return folder


@contextlib.contextmanager
def atomic_open(path: str | Path, mode: str = "w", encoding: str | None = "utf-8") -> Iterator[IO]:
    """Open a temporary file in the target's folder; on success it replaces ``path``.

    A missing folder (:func:`require_folder`) or an operating-system failure (no permission, no
    space) becomes an :class:`OutputError` naming the file, so the command line reports it in one line.
    """
    target = Path(path)
    binary = "b" in mode
    require_folder(target)
    try:
        fd, temp_name = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
    except OSError as error:
        raise OutputError(str(target), f"cannot write: {error.strerror or error}") from None
    try:
        with os.fdopen(fd, mode, encoding=None if binary else encoding) as handle:
            yield handle
            handle.flush()
            os.chmod(handle.fileno(), _final_mode(target))
            os.fsync(handle.fileno())
        os.replace(temp_name, target)
    except BaseException as error:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(temp_name)
        if isinstance(error, OSError):
            raise OutputError(str(target), f"cannot write: {error.strerror or error}") from None
        raise


def _final_mode(target: Path) -> int:
    """The permissions the file would have if written in place: the old file's, or 0o666 less the
    umask (``mkstemp`` makes its file 0o600, which would hide outputs from the group and others)."""
    try:
        return stat.S_IMODE(target.stat().st_mode)
    except FileNotFoundError:
        umask = os.umask(0)
        os.umask(umask)
        return 0o666 & ~umask


def atomic_write_text(path: str | Path, text: str) -> None:
    """Write ``text`` to ``path`` atomically."""
    with atomic_open(path, "w") as handle:
        handle.write(text)


def atomic_save(path: str | Path, writer: Callable[[IO], object], binary: bool = True) -> None:
    """Call ``writer(handle)`` on a temporary file, then move it to ``path`` (e.g. a figure)."""
    with atomic_open(path, "wb" if binary else "w") as handle:
        writer(handle)
