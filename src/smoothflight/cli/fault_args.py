"""The fault options of ``smoothflight fly``: each takes KEY=VALUE pairs separated by commas.

    --gust speed=5,t=20[,from=270][,elev=0][,shape=cos|step][,rise=1][,hold=3]   (repeatable)
    --turbulence light|moderate|severe | w20=M/S[,airspeed=5][,alt=10]
    --saturation limit=0.6[,channels=col+lon+lat+ped][,t=0]
    --stuck-actuator channel=col|lon|lat|ped|t,t=20[,value=V]                 (repeatable)
    --power-loss fraction=0.6,t=20
    --state-noise [pos=M][,vel=M/S][,att=DEG][,rate=DEG/S]
    --state-bias NAME=VALUE,...[,t=S]  (x y z m, u v w m/s, phi theta psi deg, p q r deg/s, Omega rad/s)
    --sensor-outage sensor=gps|mag|baro,t=S[,duration=S]                       (repeatable)

Times in s from Off; angles in degrees on the command line (radians inside). A value that breaks
a rule is a one-line error naming the option, exit 2.
"""

from __future__ import annotations

import argparse
import math

from smoothflight.errors import SmoothflightError, UsageError
from smoothflight.plant.gusts import Gust, GustShape
from smoothflight.sim.faults import (
    CHANNELS,
    OUTAGE_SENSORS,
    SENSED_STATES,
    TURBULENCE_LEVELS,
    Faults,
    PowerLoss,
    Saturation,
    SensorOutage,
    StateBias,
    StateNoise,
    StuckActuator,
    Turbulence,
)

DEGREE_STATES = frozenset({"phi", "theta", "psi", "p", "q", "r"})


def add_fault_arguments(parser: argparse.ArgumentParser) -> None:
    group = parser.add_argument_group("faults in flight (docs/faults.md)")
    group.add_argument(
        "--gust", action="append", default=[], metavar="speed=M/S,t=S[,...]",
        help="a discrete gust on top of the wind: speed (<= 5 m/s), start t, from (azimuth deg, default 0), "
        "elev (deg, + from above), shape cos (MIL-F-8785C 1 - cos, default) or step, rise (s, default 1), "
        "hold (s, default: held); repeatable",
    )
    group.add_argument(
        "--turbulence", metavar="LEVEL|w20=M/S",
        help="Dryden turbulence: light, moderate, severe, or w20=M/S[,airspeed=M/S][,alt=M]",
    )
    group.add_argument(
        "--saturation", metavar="limit=L[,...]",
        help="servo travel limited to |d| <= limit from t (default 0) on channels (default col+lon+lat+ped)",
    )
    group.add_argument(
        "--stuck-actuator", action="append", default=[], metavar="channel=C,t=S[,value=V]",
        help="the servo of channel (col, lon, lat, ped, t) stays from t at value (default: where it was); "
        "repeatable",
    )
    group.add_argument(
        "--power-loss", metavar="fraction=F,t=S", help="the engine gives at most fraction of its power from t"
    )
    group.add_argument(
        "--state-noise", metavar="pos=M,vel=M/S,att=DEG,rate=DEG/S",
        help="white noise (standard deviation per axis) on the state the FSM and autopilot fly on",
    )
    group.add_argument(
        "--state-bias", metavar="NAME=VALUE,...",
        help="constant offsets on that state from t (s, default 0): x y z (m), u v w (m/s), phi theta psi "
        "(deg), p q r (deg/s), Omega (rad/s)",
    )

    group.add_argument(
        "--sensor-outage", action="append", default=[], metavar="sensor=S,t=S[,duration=S]",
        help="the sensor (gps, mag, baro) delivers nothing from t for duration s (default: to the end); "
        "with --estimator ekf the filter runs without it; repeatable",
    )


def parse_pairs(
    option: str, text: str, allowed: tuple[str, ...], required: tuple[str, ...] = ()
) -> dict[str, str]:
    """``a=1,b=2`` → {"a": "1", "b": "2"}; every key allowed, none repeated, the required ones given."""
    pairs: dict[str, str] = {}
    for part in text.split(","):
        key, sep, value = part.strip().partition("=")
        if not sep or not key or not value:
            raise UsageError(f"{option}: {text!r}: needs KEY=VALUE pairs separated by commas")
        if key not in allowed:
            raise UsageError(f"{option}: unknown key {key!r} (choose from {', '.join(allowed)})")
        if key in pairs:
            raise UsageError(f"{option}: key {key!r} given twice")
        pairs[key] = value
    missing = [key for key in required if key not in pairs]
    if missing:
        raise UsageError(f"{option}: {text!r}: missing {', '.join(missing)}")
    return pairs


def number(option: str, key: str, text: str, allow_inf: bool = False) -> float:
    """A finite float (or inf when allowed), else a one-line UsageError naming option and key."""
    try:
        value = float(text)
    except ValueError:
        raise UsageError(f"{option}: {key} must be a number, got {text!r}") from None
    if math.isnan(value) or (math.isinf(value) and not (allow_inf and value > 0.0)):
        raise UsageError(f"{option}: {key} must be finite, got {text!r}")
    return value


def _built(option: str, make):
    """Build a fault; its own rule violations become this option's one-line error."""
    try:
        return make()
    except SmoothflightError as error:
        raise UsageError(f"{option}: {error}") from None


def parse_gust(text: str) -> Gust:
    option = "--gust"
    pairs = parse_pairs(option, text, ("speed", "t", "from", "elev", "shape", "rise", "hold"), ("speed", "t"))
    shapes = [shape.value for shape in GustShape]
    shape = pairs.get("shape", GustShape.ONE_MINUS_COS.value)
    if shape not in shapes:
        raise UsageError(f"{option}: shape must be one of {', '.join(shapes)}, got {shape!r}")
    values = {k: number(option, k, v, allow_inf=k == "hold") for k, v in pairs.items() if k != "shape"}
    return _built(option, lambda: Gust(
        start_s=values["t"], speed_mps=values["speed"],
        from_azimuth_rad=math.radians(values.get("from", 0.0)),
        from_elevation_rad=math.radians(values.get("elev", 0.0)), shape=GustShape(shape),
        rise_s=values.get("rise", 1.0), hold_s=values.get("hold", math.inf),
    ))


def parse_turbulence(text: str) -> Turbulence:
    option = "--turbulence"
    if text in TURBULENCE_LEVELS:
        return Turbulence(TURBULENCE_LEVELS[text])
    if "=" not in text:
        raise UsageError(f"{option}: must be {', '.join(TURBULENCE_LEVELS)} or w20=M/S[,...], got {text!r}")
    pairs = parse_pairs(option, text, ("w20", "airspeed", "alt"), ("w20",))
    values = {k: number(option, k, v) for k, v in pairs.items()}
    airspeed, altitude = values.get("airspeed", 5.0), values.get("alt", 10.0)
    return _built(option, lambda: Turbulence(values["w20"], airspeed, altitude))


def parse_saturation(text: str) -> Saturation:
    option = "--saturation"
    pairs = parse_pairs(option, text, ("limit", "channels", "t"), ("limit",))
    channels = tuple(pairs.get("channels", "col+lon+lat+ped").split("+"))
    unknown = [c for c in channels if c not in CHANNELS]
    if unknown:
        raise UsageError(f"{option}: unknown channel {unknown[0]!r} (choose from {', '.join(CHANNELS)})")
    limit, start = number(option, "limit", pairs["limit"]), number(option, "t", pairs.get("t", "0"))
    return _built(option, lambda: Saturation(limit, channels, start))


def parse_stuck(text: str) -> StuckActuator:
    option = "--stuck-actuator"
    pairs = parse_pairs(option, text, ("channel", "t", "value"), ("channel", "t"))
    channel = pairs["channel"]
    if channel not in CHANNELS:
        raise UsageError(f"{option}: unknown channel {channel!r} (choose from {', '.join(CHANNELS)})")
    start = number(option, "t", pairs["t"])
    value = number(option, "value", pairs["value"]) if "value" in pairs else None
    return _built(option, lambda: StuckActuator(pairs["channel"], start, value))


def parse_power_loss(text: str) -> PowerLoss:
    option = "--power-loss"
    pairs = parse_pairs(option, text, ("fraction", "t"), ("fraction", "t"))
    fraction, start = number(option, "fraction", pairs["fraction"]), number(option, "t", pairs["t"])
    return _built(option, lambda: PowerLoss(start, fraction))


def parse_noise(text: str) -> StateNoise:
    option = "--state-noise"
    pairs = parse_pairs(option, text, ("pos", "vel", "att", "rate"))
    values = {k: number(option, k, v) for k, v in pairs.items()}
    return _built(option, lambda: StateNoise(
        values.get("pos", 0.0), values.get("vel", 0.0), math.radians(values.get("att", 0.0)),
        math.radians(values.get("rate", 0.0)),
    ))


def parse_bias(text: str) -> StateBias:
    option = "--state-bias"
    pairs = parse_pairs(option, text, (*SENSED_STATES, "t"))
    start = number(option, "t", pairs.pop("t", "0"))
    offsets = tuple(
        (name, math.radians(number(option, name, v)) if name in DEGREE_STATES else number(option, name, v))
        for name, v in pairs.items()
    )
    return _built(option, lambda: StateBias(offsets, start))


def parse_outage(text: str) -> SensorOutage:
    option = "--sensor-outage"
    pairs = parse_pairs(option, text, ("sensor", "t", "duration"), ("sensor", "t"))
    sensor = pairs["sensor"]
    if sensor not in OUTAGE_SENSORS:
        raise UsageError(f"{option}: unknown sensor {sensor!r} (choose from {', '.join(OUTAGE_SENSORS)})")
    start = number(option, "t", pairs["t"])
    duration = math.inf
    if "duration" in pairs:
        duration = number(option, "duration", pairs["duration"], allow_inf=True)
    return _built(option, lambda: SensorOutage(sensor, start, duration))


def faults_from_args(args: argparse.Namespace) -> Faults:
    """The ``Faults`` of the command line (none given: a fault-free flight)."""
    return Faults(
        gusts=tuple(parse_gust(text) for text in args.gust),
        turbulence=parse_turbulence(args.turbulence) if args.turbulence is not None else None,
        saturation=parse_saturation(args.saturation) if args.saturation is not None else None,
        stuck=tuple(parse_stuck(text) for text in args.stuck_actuator),
        power_loss=parse_power_loss(args.power_loss) if args.power_loss is not None else None,
        noise=parse_noise(args.state_noise) if args.state_noise is not None else None,
        bias=parse_bias(args.state_bias) if args.state_bias is not None else None,
        outages=tuple(parse_outage(text) for text in args.sensor_outage),
    )
