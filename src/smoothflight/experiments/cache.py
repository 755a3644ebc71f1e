"""Per-run cache: one ``.npz`` per finished run, so an interrupted campaign resumes where it stopped.

A cached run is reused only when its fingerprint matches: the mission file's text, the
configuration, the seed, the variant (heading, takeoff, rendering), whether a trace is kept, and
the source and data files of every layer a flight depends on. Changing any of them runs the
flight again; nothing stale is reported.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

from smoothflight.atomic import atomic_open
from smoothflight.compile_cache import tree_digest
from smoothflight.experiments.flight import RunSpec
from smoothflight.experiments.record import RunRecord, from_npz, to_npz_bytes
from smoothflight.experiments.scenarios import RunKey

PACKAGE_DIR = Path(__file__).resolve().parents[1]
FLIGHT_LAYERS = (
    "mission.py",
    "errors.py",
    "formats",
    "trajectory",
    "fsm",
    "control",
    "plant",
    "sensors",
    "estimation",
    "sim",
    "data",
    "experiments/flight.py",
    "view/track.py",
)
"""Paths inside the package whose content decides a flight's numbers."""


def code_fingerprint(package_dir: Path = PACKAGE_DIR) -> str:
    """SHA-256 over the relative path and bytes of every source and data file of ``FLIGHT_LAYERS``."""
    return tree_digest(package_dir, FLIGHT_LAYERS, (".py", ".yaml", ".json"))


def run_fingerprint(spec: RunSpec, code: str) -> str:
    """What a cached record must have been computed from to be reused for ``spec`` (a vehicle of
    the user's own adds its files' digest; the packaged one is part of ``code``)."""
    inputs = {
        "mission_sha256": spec.scenario.text_sha256,
        "scenario": spec.scenario.name,
        "config": spec.config,
        "seed": spec.seed,
        "ends": spec.ends.value,
        "trace": spec.with_trace,
        "estimator": spec.estimator,
        "variant": spec.variant.as_dict(),
        "code": code,
    }
    if not spec.vehicle.packaged:
        inputs["vehicle_sha256"] = spec.vehicle.files_sha256
    return hashlib.sha256(json.dumps(inputs, sort_keys=True).encode()).hexdigest()


class RunCache:
    """The folder of cached runs, ``<out>/cache/<scenario>/<config>/seed-<n>.npz``."""

    def __init__(self, folder: Path) -> None:
        self.folder = Path(folder)

    def path(self, key: RunKey) -> Path:
        return self.folder / key.scenario / key.config / f"seed-{key.seed}.npz"

    def load(self, key: RunKey, fingerprint: str) -> RunRecord | None:
        """The cached record of ``key`` if there is one computed from the same inputs."""
        path = self.path(key)
        if not path.is_file():
            return None
        try:
            with path.open("rb") as handle:
                record, stored = from_npz(handle)
        except (OSError, ValueError, KeyError):
            # An unreadable entry is only a missed cache hit: the run is flown again and rewritten.
            return None
        return record if stored == fingerprint and record.key == key else None

    def store(self, record: RunRecord, fingerprint: str) -> None:
        data = to_npz_bytes(record, fingerprint)
        path = self.path(record.key)
        # The cache's own layout under the campaign's output folder, which exists.
        path.parent.mkdir(parents=True, exist_ok=True)
        with atomic_open(path, "wb") as handle:
            handle.write(data)
