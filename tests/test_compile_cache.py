"""The compile cache is dropped when any source compiled code depends on changes, and only then; the
check runs when a compiled layer is first imported, not at ``import smoothflight``."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import smoothflight
from smoothflight.compile_cache import COMPILE_S, COMPILING, cache_files, prepare, refresh, source_digest


def _package(tmp_path):
    package = tmp_path / "pkg"
    (package / "plant" / "__pycache__").mkdir(parents=True)
    (package / "cli" / "__pycache__").mkdir(parents=True)
    (package / "plant" / "dynamics.py").write_text("K = 1\n")
    (package / "cli" / "main.py").write_text("# not compiled\n")
    return package


def _cached(package):
    for name in ("integrate.step-1.py311.nbi", "integrate.step-1.py311.1.nbc"):
        (package / "plant" / "__pycache__" / name).write_bytes(b"cache")
    (package / "plant" / "__pycache__" / "dynamics.cpython-311.pyc").write_bytes(b"bytecode")


def test_caches_built_from_other_sources_are_deleted_once(tmp_path, monkeypatch):
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    package, stamp = _package(tmp_path), tmp_path / "stamp"
    _cached(package)
    assert refresh(package, stamp)  # no stamp yet: built from unknown sources
    assert cache_files(package) == []
    assert (package / "plant" / "__pycache__" / "dynamics.cpython-311.pyc").exists()
    assert stamp.read_text() == source_digest(package)
    _cached(package)
    assert not refresh(package, stamp)  # same sources: the caches stay
    assert len(cache_files(package)) == 2
    (package / "cli" / "main.py").write_text("# edited, outside the compiled layers\n")
    assert not refresh(package, stamp)
    (package / "plant" / "dynamics.py").write_text("K = 2\n")  # a constant compiled code reads
    assert refresh(package, stamp)
    assert cache_files(package) == []


def test_a_cache_folder_of_the_users_own_is_left_alone(tmp_path, monkeypatch):
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "elsewhere"))
    package, stamp = _package(tmp_path), tmp_path / "stamp"
    _cached(package)
    assert not refresh(package, stamp)
    assert len(cache_files(package)) == 2 and not stamp.exists()


def test_numba_is_about_to_compile_when_the_caches_are_stale_or_missing(tmp_path, monkeypatch):
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    package, stamp = _package(tmp_path), tmp_path / "stamp"
    assert prepare(package, stamp)  # no cache yet: cold
    _cached(package)
    assert not prepare(package, stamp)  # built from these sources
    (package / "plant" / "dynamics.py").write_text("K = 3\n")
    assert prepare(package, stamp)  # stale, and deleted
    assert cache_files(package) == []


def test_the_stamp_is_written_where_no_bytecode_folder_exists_yet(tmp_path, monkeypatch):
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    package, stamp = _package(tmp_path), tmp_path / "pkg" / "__pycache__" / "stamp"
    assert prepare(package, stamp)  # a fresh checkout: no cache, no __pycache__ of the package
    assert stamp.read_text() == source_digest(package)
    _cached(package)  # what numba then builds
    assert not prepare(package, stamp)  # the next run keeps it
    assert len(cache_files(package)) == 2


def _copy_of_the_package(tmp_path):
    """The package's sources in a folder of their own, with a stale numba cache file."""
    source = Path(smoothflight.__file__).resolve().parent
    copy = tmp_path / "smoothflight"
    shutil.copytree(source, copy, ignore=shutil.ignore_patterns("__pycache__"))
    stale = copy / "fsm" / "__pycache__" / "step.segment_tick-1.py311.nbi"
    stale.parent.mkdir()
    stale.write_bytes(b"stale")
    return stale


def _python(tmp_path, code):
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    # Without the JIT the layers import without compiling: what is tested is the cache check.
    env.update(PYTHONPATH=str(tmp_path), NUMBA_DISABLE_JIT="1")
    return subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True, cwd=tmp_path
    )


def test_importing_the_package_deletes_no_files_and_says_nothing(tmp_path):
    stale = _copy_of_the_package(tmp_path)
    done = _python(tmp_path, "import smoothflight, smoothflight.errors, smoothflight.trajectory.plan")
    assert stale.exists() and done.stderr == ""


@pytest.mark.parametrize("layer", ["plant", "control", "fsm", "sim", "bench"])
def test_the_first_compiled_layer_imported_checks_the_cache_and_says_numba_will_compile(tmp_path, layer):
    stale = _copy_of_the_package(tmp_path)
    done = _python(tmp_path, f"import smoothflight.{layer}")
    assert not stale.exists()
    assert done.stderr.splitlines() == [COMPILING.format(COMPILE_S)]
