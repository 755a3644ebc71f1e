"""Atomic output: write to a temporary file beside the target, then rename over it, so an
interrupted run never leaves a half-written file and an old file is only replaced by a whole one."""

from __future__ import annotations

import contextlib
import os
import stat
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import IO

from smoothflight.errors import OutputError


@contextlib.contextmanager
def atomic_open(path: str | Path, mode: str = "w", encoding: str | None = "utf-8") -> Iterator[IO]:
    """Open a temporary file in the target's folder; on success it replaces ``path``.

    An operating-system failure (no permission, no space, the target is a folder) becomes an
    :class:`OutputError` naming the file, so the command line reports it in one line.
    """
    target = Path(path)
    binary = "b" in mode
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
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
