"""The compile cache is dropped when any source compiled code depends on changes, and only then."""

from __future__ import annotations

from smoothflight.compile_cache import cache_files, refresh, source_digest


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
