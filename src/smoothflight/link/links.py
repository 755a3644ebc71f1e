"""The vehicle's MAVLink links: ``udpout:``, ``udpin:`` and ``tcpin:`` URLs opened with pymavlink.

- ``udpout:HOST:PORT`` sends to HOST:PORT from a port of its own and hears whoever replies to that
  port (PX4's simulator talks to QGroundControl on 14550 and to MAVSDK on 14540 this way);
- ``udpin:HOST:PORT`` listens on HOST:PORT and sends to every address that has sent to it;
- ``tcpin:HOST:PORT`` listens for one TCP client at a time.

Every link speaks MAVLink 2 from its first byte (pymavlink's v2 dialect module, not the v1 one
mavutil starts with), parses robustly (garbage and bad CRCs come back as BAD_DATA, never raise)
and, with a signing key, signs what it sends and drops what is not signed with that key. A link
notes the clients it hears (system/component ids) and when one goes silent, on the wall clock:
a client's heartbeat rate does not follow the vehicle's simulated time.

Sending is batched: a link collects the packets it is given and writes them as one datagram (on
``tcpin``, one write to the stream) when the next would take it past ``DATAGRAM_BYTES`` or when
the vehicle loop calls :meth:`Link.flush` (before it waits on the wall clock, after it answers
what it received, at exit). PX4 and ArduPilot put one packet in each datagram; the MAVLink
parsers of pymavlink, MAVSDK and QGroundControl read a datagram as a byte stream and take every
packet in it, and at ``--speedup max`` one system call per packet would cost more than the flight
(docs/link.md, "Datagrams").
"""

from __future__ import annotations

import ipaddress
from dataclasses import dataclass
from typing import Any

from pymavlink import mavutil
from pymavlink.dialects.v20 import common as mavlink2

from smoothflight.errors import UsageError

__all__ = [
    "DATAGRAM_BYTES",
    "DEFAULT_LINKS",
    "SCHEMES",
    "SILENT_AFTER_S",
    "Link",
    "LinkUrl",
    "is_loopback",
    "open_link",
    "parse_link",
]

SCHEMES = ("udpout", "udpin", "tcpin")
DEFAULT_LINKS = ("udpout:127.0.0.1:14550", "udpout:127.0.0.1:14540")
"""PX4's simulator: QGroundControl listens on 14550, MAVSDK and offboard scripts on 14540."""

SILENT_AFTER_S = 5.0
"""Wall-clock seconds without a message after which a client is reported silent."""

DATAGRAM_BYTES = 1400
"""The most a batch of packets fills of one datagram: below Ethernet's 1472-byte UDP payload, so
nothing is fragmented on the way."""

_RULE = "must read udpout:HOST:PORT, udpin:HOST:PORT or tcpin:HOST:PORT (PORT 0 to 65535; 0 only to listen)"


@dataclass(frozen=True)
class LinkUrl:
    """One ``--link`` value."""

    scheme: str
    host: str
    port: int

    @property
    def text(self) -> str:
        return f"{self.scheme}:{self.host}:{self.port}"


def parse_link(text: str) -> LinkUrl:
    """``text`` as a link URL, or a UsageError naming it and the rule."""
    scheme, _, rest = text.partition(":")
    host, _, port_text = rest.rpartition(":")
    if scheme not in SCHEMES or not host or not port_text.isdigit():
        raise UsageError(f"--link: {text!r}: {_RULE}")
    port = int(port_text)
    if port > 65535 or (port == 0 and scheme == "udpout"):
        raise UsageError(f"--link: {text!r}: {_RULE}")
    return LinkUrl(scheme, host, port)


def is_loopback(url: LinkUrl) -> bool:
    """Whether only this machine can reach the link's address."""
    if url.host == "localhost":
        return True
    try:
        return ipaddress.ip_address(url.host).is_loopback
    except ValueError:
        return False


class _Batch:
    """The packets a link has packed and not yet written: pymavlink's ``MAVLink.file``."""

    def __init__(self, connection: Any) -> None:
        self._connection = connection
        self._pending = bytearray()

    def write(self, packet: bytes) -> None:
        if len(self._pending) + len(packet) > DATAGRAM_BYTES:
            self.flush()
        self._pending += packet

    def flush(self) -> None:
        if self._pending:
            self._connection.write(bytes(self._pending))
            self._pending.clear()


class Link:
    """One open link: non-blocking receive, batched send to its peers, the clients it has heard."""

    def __init__(self, url: LinkUrl, connection: Any) -> None:
        self.url = url
        self.connection = connection
        self.mav: mavlink2.MAVLink = connection.mav
        self._batch = _Batch(connection)
        self.mav.file = self._batch
        self.clients: dict[tuple[int, int], float] = {}
        self._own_system = connection.source_system

    @property
    def address(self) -> tuple[str, int]:
        """The local address the link's socket is bound to."""
        sock = getattr(self.connection, "listen", None) or self.connection.port
        host, port = sock.getsockname()[:2]
        return host, port

    def receive(self) -> list[Any]:
        """Every message waiting on the link, BAD_DATA included (the caller counts and drops it)."""
        messages: list[Any] = []
        while True:
            try:
                msg = self.connection.recv_msg()
            except (OSError, mavlink2.MAVError):
                # A peer's bytes that pymavlink's robust parser still trips on: dropped like garbage.
                continue
            if msg is None:
                return messages
            messages.append(msg)

    def send(self, msg: Any) -> bytes:
        """Pack ``msg`` for this link (its sequence number, its signature) into the batch; its bytes."""
        self.mav.send(msg)
        return bytes(msg.get_msgbuf())

    def flush(self) -> None:
        """Write the batch now."""
        self._batch.flush()

    def heard(self, msg: Any, now_s: float) -> str:
        """Note the sender of a valid message; a line to print when it is a new client, else ""."""
        key = (msg.get_srcSystem(), msg.get_srcComponent())
        if key[0] == self._own_system:
            return ""
        new = key not in self.clients
        self.clients[key] = now_s
        return f"{self.url.text}: client {key[0]}/{key[1]} connected" if new else ""

    def silent(self, now_s: float) -> list[str]:
        """Lines for the clients silent for ``SILENT_AFTER_S``; they are forgotten until heard again."""
        gone = [key for key, seen in self.clients.items() if now_s - seen > SILENT_AFTER_S]
        for key in gone:
            del self.clients[key]
        return [f"{self.url.text}: client {s}/{c} silent for {SILENT_AFTER_S:g} s" for s, c in gone]

    def dropped_signatures(self) -> int:
        """Messages dropped for a missing, wrong or replayed signature."""
        # pymavlink counts every dropped message in reject_count (a bad signature in badsig_count too).
        signing = self.mav.signing
        return 0 if signing.secret_key is None else signing.reject_count

    def close(self) -> None:
        self.flush()
        self.connection.close()


def _reject_unsigned(mav: Any, msg_id: int) -> bool:
    return False


def open_link(url: LinkUrl, system_id: int, signing_key: bytes | None = None) -> Link:
    """Open ``url`` as component 1 of ``system_id``; a UsageError when its socket cannot be opened."""
    try:
        connection = mavutil.mavlink_connection(
            url.text, source_system=system_id, source_component=mavlink2.MAV_COMP_ID_AUTOPILOT1
        )
    except (OSError, ValueError) as error:
        reason = error.strerror if isinstance(error, OSError) and error.strerror else str(error)
        raise UsageError(f"--link: {url.text}: cannot open: {reason}") from None
    # Speak MAVLink 2 at once, whatever mavutil's process-wide default is.
    mav = mavlink2.MAVLink(connection, srcSystem=system_id, srcComponent=mavlink2.MAV_COMP_ID_AUTOPILOT1)
    mav.robust_parsing = True
    connection.mav = mav
    connection.first_byte = False
    connection.WIRE_PROTOCOL_VERSION = "2.0"
    if signing_key is not None:
        # The initial timestamp is the wall clock, as the signing specification asks.
        connection.setup_signing(signing_key, sign_outgoing=True, allow_unsigned_callback=_reject_unsigned)
    return Link(url, connection)

