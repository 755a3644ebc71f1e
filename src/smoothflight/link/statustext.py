"""STATUSTEXT messages: one line of text for the ground station's message panel.

MAVLink 2 carries at most 50 bytes per STATUSTEXT; a longer line goes out in chunks that share
a non-zero ``id`` and count up ``chunk_seq``, the last one shorter than 50 bytes (or followed by
an empty chunk), as the message definition says; QGroundControl joins them. Text is UTF-8 and a
chunk never splits a character; line breaks, NULs and other unprintable characters become spaces
(a NUL would end the text), runs of spaces one.
"""

from __future__ import annotations

from pymavlink.dialects.v20 import common as mavlink2

__all__ = ["CHUNK_BYTES", "StatusText"]

CHUNK_BYTES = 50
"""The STATUSTEXT text field (char[50])."""


def _chunks(data: bytes) -> list[bytes]:
    chunks = []
    while len(data) >= CHUNK_BYTES:
        cut = CHUNK_BYTES
        while cut < len(data) and data[cut] & 0xC0 == 0x80:
            cut -= 1  # a UTF-8 continuation byte: cut before its character
        chunks.append(data[:cut])
        data = data[cut:]
    chunks.append(data)
    return chunks


class StatusText:
    """Builds STATUSTEXT messages, numbering the multi-chunk ones (ids 1…65535, then again)."""

    def __init__(self) -> None:
        self._last_id = 0

    def messages(self, severity: int, text: str) -> list[mavlink2.MAVLink_statustext_message]:
        """The STATUSTEXT message(s) carrying ``text`` (a MAV_SEVERITY)."""
        line = " ".join("".join(c if c.isprintable() else " " for c in text).split())
        data = line.encode("utf-8")
        if len(data) <= CHUNK_BYTES:
            return [mavlink2.MAVLink_statustext_message(severity, data)]
        self._last_id = self._last_id % 0xFFFF + 1
        return [
            mavlink2.MAVLink_statustext_message(severity, chunk, self._last_id, number)
            for number, chunk in enumerate(_chunks(data))
        ]
