"""MAVLink 2 packets of the vehicle's unsigned messages, framed without pymavlink's per-packet objects.

pymavlink's ``MAVLink.send`` builds a header object and two CRC objects for every packet, about
5 µs, as much as the simulated flight spends on a second of flight at ``--speedup max``. A
message whose fields are all scalars is framed here from pymavlink's own description of it (the
class's ``unpacker`` struct in wire order, ``ordered_fieldnames``, ``crc_extra``), with the
CRC-16/MCRF4XX of the ``fastcrc`` package pymavlink itself uses: the same bytes as
``msg.pack(mav)`` (tests/link/test_framing.py). Messages with array or text fields and signed
links go through pymavlink (links.py).
"""

from __future__ import annotations

import struct
from operator import attrgetter
from typing import Any

from fastcrc.crc16 import mcrf4xx

__all__ = ["frame"]

MAVLINK2_STX = 0xFD
_HEADER = struct.Struct("<BBBBBBBHB")
_CRC = struct.Struct("<H")

_layouts: dict[type, tuple[Any, Any, bytes, int] | None] = {}


def _layout(cls: type) -> tuple[Any, Any, bytes, int] | None:
    """(the fields' getter in wire order, the payload struct, crc_extra as a byte, the id), or None
    for a message with an array or text field."""
    if any(cls.array_lengths):  # type: ignore[attr-defined]
        return None
    names = cls.ordered_fieldnames  # type: ignore[attr-defined]
    getter = attrgetter(*names) if len(names) > 1 else (lambda msg: (getattr(msg, names[0]),))
    return getter, cls.unpacker, bytes((cls.crc_extra,)), cls.id  # type: ignore[attr-defined]


def frame(msg: Any, seq: int, system: int, component: int) -> bytes | None:
    """The unsigned MAVLink 2 packet of ``msg`` with sequence number ``seq`` from ``system``/
    ``component``, as pymavlink packs it (trailing zero bytes of the payload cut, one kept); None
    for a message this does not frame."""
    cls = type(msg)
    layout = _layouts.get(cls, ...)
    if layout is ...:
        layout = _layouts[cls] = _layout(cls)
    if layout is None:
        return None
    getter, payload_struct, crc_extra, msg_id = layout
    payload = payload_struct.pack(*getter(msg)).rstrip(b"\0") or b"\0"
    header = _HEADER.pack(
        MAVLINK2_STX, len(payload), 0, 0, seq, system, component, msg_id & 0xFFFF, msg_id >> 16
    )
    body = header + payload
    return body + _CRC.pack(mcrf4xx(body[1:] + crc_extra))
