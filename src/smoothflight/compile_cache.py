"""numba's on-disk cache, kept consistent with every source file compiled code depends on.

numba re-checks a cached function against its own file only (modification time and size). A
function compiled into another one — the derivative into the RK4 step, the cascade and the plant
into the closed loop's tick, the heading into the FSM's segment step — and the module constants
they read (state indices, log columns, v_ε) are frozen into the caller's cache: edit them, and
the caller keeps running the old code, silently. So before the first module with compiled code
loads (each compiled layer's ``__init__`` calls :func:`ensure`; ``import smoothflight`` alone
touches nothing), the package hashes the source of the layers with compiled code
(``COMPILED_LAYERS``); when the hash differs from the one the caches were built from, it deletes
the package's cache files, and numba compiles afresh. When numba is about to compile (those
caches stale, or none yet), one line on stderr says so and how long it takes.

Only the default cache, ``__pycache__`` beside the sources, is managed (a developer's checkout);
with ``NUMBA_CACHE_DIR`` set, or a package folder that cannot be written, nothing is done.
"""

from __future__ import annotations

import hashlib
import os
import sys
from pathlib import Path

from smoothflight.atomic import atomic_write_text
from smoothflight.errors import OutputError

PACKAGE_DIR = Path(__file__).resolve().parent
COMPILED_LAYERS = ("mission.py", "native.py", "angles.py", "plant", "control", "fsm", "sim", "bench")
"""The package's modules with compiled code, and those whose constants compiled code reads."""
STAMP = PACKAGE_DIR / "__pycache__" / "numba-sources.sha256"
COMPILING = (
    "smoothflight: numba is compiling the numerical code (no up-to-date cache): about {} s of CPU time, once"
)
COMPILE_S = 25
"""The CPU time a cold compile took on the development machine, rounded up: 22.6 s for ``fly
--estimator ekf`` against 5.4 s with the cache (docs/sim.md); a busy machine takes longer."""
_ensured = False


def tree_digest(package_dir: Path, layers: tuple[str, ...], suffixes: tuple[str, ...]) -> str:
    """SHA-256 over the relative path and bytes of every file with one of ``suffixes`` in
    ``layers`` (files, or folders searched whole) of ``package_dir``."""
    digest = hashlib.sha256()
    for layer in layers:
        root = package_dir / layer
        files = [root] if root.is_file() else sorted(p for p in root.rglob("*") if p.is_file())
        for path in files:
            if path.suffix in suffixes:
                digest.update(str(path.relative_to(package_dir)).encode())
                digest.update(path.read_bytes())
    return digest.hexdigest()


def source_digest(package_dir: Path = PACKAGE_DIR) -> str:
    """SHA-256 over the relative path and bytes of every ``.py`` file of ``COMPILED_LAYERS``."""
    return tree_digest(package_dir, COMPILED_LAYERS, (".py",))


def cache_files(package_dir: Path = PACKAGE_DIR) -> list[Path]:
    """numba's index and data files in the package's ``__pycache__`` folders."""
    return [path for pattern in ("*.nbi", "*.nbc") for path in package_dir.rglob(f"__pycache__/{pattern}")]


def refresh(package_dir: Path = PACKAGE_DIR, stamp: Path = STAMP) -> bool:
    """Delete the cache files if they were built from other sources; True when it deleted them."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        return False
    digest = source_digest(package_dir)
    try:
        if stamp.read_text(encoding="ascii") == digest:
            return False
    except (OSError, UnicodeDecodeError):
        pass
    try:
        stale = cache_files(package_dir)
        for path in stale:
            path.unlink(missing_ok=True)
        # A fresh checkout run without bytecode files (PYTHONDONTWRITEBYTECODE) has no __pycache__
        # yet: without the stamp, the next run would delete the caches this one builds.
        stamp.parent.mkdir(parents=True, exist_ok=True)
        atomic_write_text(stamp, digest)
    except (OSError, OutputError):
        return False
    return bool(stale)


def prepare(package_dir: Path = PACKAGE_DIR, stamp: Path = STAMP) -> bool:
    """:func:`refresh`; True when numba is about to compile: the caches were stale, or there are none."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        return False
    return refresh(package_dir, stamp) or not cache_files(package_dir)


def ensure() -> None:
    """Once per process, before a compiled module loads: :func:`prepare` the package's cache, and
    say on stderr when numba is about to compile."""
    global _ensured
    if _ensured:
        return
    _ensured = True
    if prepare():
        print(COMPILING.format(COMPILE_S), file=sys.stderr, flush=True)
