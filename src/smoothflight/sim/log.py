"""The flight log: one row per control tick, every reference, plant state, input and the wind.

Row k belongs to t_k = k T_s and holds what the loop saw and did at that tick: the plant state
x(t_k) (the c.g., ``plant.state`` order), the FSM output Δ in force (λ of the state entered at
the previous tick, so the reference for t_k), the autopilot's attitude references and the
inputs δ it computed, and the wind held over [t_k, t_k+1). The table is one preallocated
float64 array; columns are addressed by name. The run's settings (seed, configuration, the
reference-point offset, why it ended) travel with it as ``meta``.

Files: CSV (``# key: json`` header lines, a column row, every value written with 17 significant
digits so it reads back bit for bit) or compressed ``.npz`` (the table, the column names and the
metadata as JSON). Both are written through ``smoothflight.atomic``.

A run on the estimate (``--estimator ekf``) adds a second table of the same rows, ``estimate``:
x̂ in plant order (``<state>_hat``), the estimation error δx = x − x̂ in the filter's error
coordinates (``err_*``: position, velocity, attitude as a small rotation in body axes, gyro and
accelerometer biases), the sonar height the FSM was given and the NEES δxᵀP⁻¹δx. Its rows before
the filter is initialised (Off, Ground) are NaN. Files append its columns after the flight table's;
a log without it is exactly the log of a run on the true state.
"""

from __future__ import annotations

import io
import json
import zipfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from smoothflight.atomic import atomic_open
from smoothflight.errors import SmoothflightError
from smoothflight.plant.state import STATE_NAMES

TICK_COLUMNS = ("t", "m0", "m_a", "contact")
"""Time (s), FSM mode m₀, the pilot's switch m_a, plant ground contact (1 = skids on the ground, or
met it in the tick before)."""
REFERENCE_COLUMNS = (
    "x_fsm", "y_fsm", "z_fsm", "vx_fsm", "vy_fsm", "vz_fsm", "psi_fsm", "phi_ref", "theta_ref",
)
"""Δ = ⟨x_fsm, v_fsm, ψ_fsm⟩ (NED m, m/s, rad; the mission's frame) and the autopilot's φ_ref, θ_ref."""
INPUT_COLUMNS = ("d_col", "d_lon", "d_lat", "d_ped", "d_t")
WIND_COLUMNS = ("wind_n", "wind_e", "wind_d")
COLUMNS = TICK_COLUMNS + REFERENCE_COLUMNS + STATE_NAMES + INPUT_COLUMNS + WIND_COLUMNS

HAT_COLUMNS = tuple(f"{name}_hat" for name in STATE_NAMES)
"""x̂ in ``plant.state`` order (a1, b1, Ω, ω_i and fuel are passed through from the true state)."""
ERROR_COLUMNS = tuple(
    f"err_{quantity}{axis}" for quantity in ("p", "v", "th", "bg", "ba") for axis in ("x", "y", "z")
)
"""δx = (p − p̂, v − v̂ (NED m, m/s), δθ (rad, body axes), b_g − b̂_g (rad/s), b_a − b̂_a (m/s²))."""
ESTIMATE_COLUMNS = HAT_COLUMNS + ERROR_COLUMNS + ("height_agl", "nees")
"""``height_agl``: the sonar's height of the skids the FSM was given (m, NaN: none in range)."""
ESTIMATE_INDEX = {name: k for k, name in enumerate(ESTIMATE_COLUMNS)}
HAT_START = 0
ERROR_START = len(HAT_COLUMNS)

INDEX = {name: k for k, name in enumerate(COLUMNS)}
STATE_START = len(TICK_COLUMNS) + len(REFERENCE_COLUMNS)
INPUT_START = STATE_START + len(STATE_NAMES)
WIND_START = INPUT_START + len(INPUT_COLUMNS)

CSV_MAGIC = "# smoothflight flight log"
CSV_FORMAT = "%.17g"
"""17 significant digits: every float64 survives the text round trip exactly."""


class LogError(SmoothflightError):
    """A log file that cannot be read back; the message names the file and the rule."""


@dataclass(frozen=True)
class FlightLog:
    """``data[k, INDEX[name]]`` is column ``name`` at tick k; ``meta`` holds the run's settings;
    ``estimate`` (same rows, ``ESTIMATE_COLUMNS``) is there when the run flew on the estimate."""

    data: np.ndarray
    meta: dict[str, Any]
    estimate: np.ndarray | None = None

    def __getitem__(self, name: str) -> np.ndarray:
        if name in INDEX:
            return self.data[:, INDEX[name]]
        if self.estimate is not None and name in ESTIMATE_INDEX:
            return self.estimate[:, ESTIMATE_INDEX[name]]
        raise KeyError(name)

    def __len__(self) -> int:
        return self.data.shape[0]

    @property
    def states(self) -> np.ndarray:
        """The plant states x(t_k), (n, 17) in ``plant.state`` order."""
        return self.data[:, STATE_START:INPUT_START]

    @property
    def columns(self) -> tuple[str, ...]:
        """Every column name, the estimate's after the flight table's."""
        return COLUMNS if self.estimate is None else COLUMNS + ESTIMATE_COLUMNS

    @property
    def inputs(self) -> np.ndarray:
        """δ_col, δ_lon, δ_lat, δ_ped, δ_t, (n, 5)."""
        return self.data[:, INPUT_START:WIND_START]


def empty_table(rows: int) -> np.ndarray:
    """The preallocated table of a run of at most ``rows`` ticks (NaN until written)."""
    return np.full((rows, len(COLUMNS)), np.nan)


def write_log(log: FlightLog, path: str | Path) -> None:
    """Write ``log`` as CSV, or as compressed npz when ``path`` ends in ``.npz`` (atomically)."""
    target = Path(path)
    table = log.data if log.estimate is None else np.hstack([log.data, log.estimate])
    if target.suffix.lower() == ".npz":
        with atomic_open(target, "wb") as handle:
            np.savez_compressed(
                handle, data=table, columns=np.array(log.columns), meta=np.array(json.dumps(log.meta))
            )
        return
    with atomic_open(target, "w") as handle:
        handle.write(CSV_MAGIC + "\n")
        for key, value in log.meta.items():
            handle.write(f"# {key}: {json.dumps(value)}\n")
        handle.write(",".join(log.columns) + "\n")
        np.savetxt(handle, table, fmt=CSV_FORMAT, delimiter=",")


def read_log(path: str | Path) -> FlightLog:
    """A log written by :func:`write_log` (CSV or npz), bit-identical to the one written."""
    source = Path(path)
    try:
        raw = source.read_bytes()
    except OSError as error:
        raise LogError(f"{source}: cannot be read ({error.strerror})") from None
    if source.suffix.lower() == ".npz":
        return _read_npz(source, raw)
    return _read_csv(source, raw.decode("utf-8", errors="replace"))


def _read_npz(source: Path, raw: bytes) -> FlightLog:
    try:
        with np.load(io.BytesIO(raw), allow_pickle=False) as archive:
            data, columns, meta = archive["data"], archive["columns"], str(archive["meta"])
    except (OSError, ValueError, KeyError, zipfile.BadZipFile) as error:
        raise LogError(f"{source}: not a smoothflight npz log ({error})") from None
    width = _check_columns(source, tuple(str(c) for c in columns))
    return _split(np.asarray(data, dtype=float), json.loads(meta), width)


def _read_csv(source: Path, text: str) -> FlightLog:
    lines = text.splitlines()
    if not lines or lines[0] != CSV_MAGIC:
        raise LogError(f"{source}: line 1: not a smoothflight flight log (expected {CSV_MAGIC!r})")
    meta: dict[str, Any] = {}
    k = 1
    while k < len(lines) and lines[k].startswith("# "):
        key, sep, value = lines[k][2:].partition(": ")
        try:
            meta[key] = json.loads(value)
        except json.JSONDecodeError:
            sep = ""
        if not sep:
            raise LogError(f"{source}: line {k + 1}: metadata must read '# key: json value'")
        k += 1
    if k >= len(lines):
        raise LogError(f"{source}: no column header")
    width = _check_columns(source, tuple(lines[k].split(",")))
    body = lines[k + 1 :]
    data = np.empty((len(body), width))
    for row, line in enumerate(body):
        fields = line.split(",")
        if len(fields) != width:
            raise LogError(f"{source}: line {k + 2 + row}: {len(fields)} values, expected {width}")
        try:
            data[row] = [float(field) for field in fields]
        except ValueError:
            raise LogError(f"{source}: line {k + 2 + row}: values must be numbers") from None
    return _split(data, meta, width)


def _split(table: np.ndarray, meta: dict[str, Any], width: int) -> FlightLog:
    """The flight table and, for a log with the estimate's columns, the estimate table."""
    if width == len(COLUMNS):
        return FlightLog(np.ascontiguousarray(table), meta)
    return FlightLog(
        np.ascontiguousarray(table[:, : len(COLUMNS)]), meta, np.ascontiguousarray(table[:, len(COLUMNS) :])
    )


def _check_columns(source: Path, columns: tuple[str, ...]) -> int:
    """How many columns the log has: the flight table's, or those and the estimate's."""
    if columns not in (COLUMNS, COLUMNS + ESTIMATE_COLUMNS):
        raise LogError(f"{source}: columns do not match this version's flight log ({len(COLUMNS)} columns)")
    return len(columns)
