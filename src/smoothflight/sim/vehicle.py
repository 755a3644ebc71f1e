"""The vehicle a flight flies: the plant's parameters and the autopilot's configuration, either the
packaged X-Cell and its designed gains or the files a user gives (``--params``, ``--gains``)."""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from pathlib import Path

from smoothflight.control.autopilot import AutopilotConfig
from smoothflight.control.gains import load_config
from smoothflight.plant.params import XCellParams, load_params


@dataclass(frozen=True)
class Vehicle:
    """A vehicle's parameters and autopilot (None: the packaged one) and a digest of the files they
    were read from, which a cached campaign run must match."""

    params: XCellParams | None = None
    autopilot: AutopilotConfig | None = None
    files_sha256: str = ""

    @property
    def packaged(self) -> bool:
        return self.params is None and self.autopilot is None


def _digest(paths: tuple[str | Path | None, ...]) -> str:
    digest = hashlib.sha256()
    for path in paths:
        digest.update(b"packaged" if path is None else Path(path).read_bytes())
        digest.update(b"\0")
    return digest.hexdigest()


def load_vehicle(params_path: str | Path | None = None, gains_path: str | Path | None = None) -> Vehicle:
    """The vehicle of a parameter file and a gains file (each None: the packaged one); a bad file
    raises the plant's or the control layer's error naming the file, the item and the rule."""
    params = load_params(params_path) if params_path is not None else None
    autopilot = load_config(gains_path) if gains_path is not None else None
    if params is None and autopilot is None:
        return Vehicle()
    return Vehicle(params, autopilot, _digest((params_path, gains_path)))
