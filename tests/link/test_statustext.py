"""STATUSTEXT chunking as the message definition gives it, read back through pymavlink."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st
from pymavlink.dialects.v20 import common as mavlink2

from smoothflight.link.statustext import CHUNK_BYTES, StatusText


def received(msg: mavlink2.MAVLink_message) -> mavlink2.MAVLink_message:
    """``msg`` decoded after packing, its text as the bytes on the wire (pymavlink shows char
    fields as ASCII)."""
    packer = mavlink2.MAVLink(None, srcSystem=1, srcComponent=1)
    back = mavlink2.MAVLink(None).parse_char(msg.pack(packer))
    frame = bytes(back.get_msgbuf())
    payload = frame[10 : 10 + frame[1]]  # after the 10-byte MAVLink 2 header; severity first
    back.text = payload[1 : 1 + CHUNK_BYTES].rstrip(b"\0")
    return back


def test_a_short_line_is_one_message_without_id():
    (msg,) = StatusText().messages(mavlink2.MAV_SEVERITY_INFO, "Takeoff → Hover at 10.0 m")
    back = received(msg)
    expected = (6, "Takeoff → Hover at 10.0 m".encode(), 0, 0)
    assert (back.severity, back.text, back.id, back.chunk_seq) == expected


def test_a_long_line_goes_in_numbered_chunks_that_join_to_it():
    text = "mission upload: item 3: the reference velocity jumps by 4.2 m/s here, more than 2.5 m/s"
    texts = StatusText()
    first = [received(m) for m in texts.messages(mavlink2.MAV_SEVERITY_ERROR, text)]
    second = texts.messages(mavlink2.MAV_SEVERITY_ERROR, text)
    assert len(first) == 2 and {m.id for m in first} == {1} and {m.id for m in second} == {2}
    assert [m.chunk_seq for m in first] == [0, 1]
    assert first[0].text == text[:CHUNK_BYTES].encode() and b"".join(m.text for m in first) == text.encode()


def test_a_line_of_whole_chunks_ends_with_an_empty_one():
    msgs = StatusText().messages(mavlink2.MAV_SEVERITY_INFO, "x" * (2 * CHUNK_BYTES))
    assert [len(m.text) for m in msgs] == [CHUNK_BYTES, CHUNK_BYTES, 0]


def test_unprintable_characters_become_spaces():
    (msg,) = StatusText().messages(mavlink2.MAV_SEVERITY_INFO, "a\x00b\n\tc  d")
    assert received(msg).text == b"a b c d"


_printable = st.characters(categories=("L", "M", "N", "P", "S", "Zs"))


@settings(max_examples=100, deadline=None)
@given(st.text(_printable, min_size=1, max_size=300))
def test_chunks_never_split_a_character(text):
    line = " ".join(text.split())
    msgs = [received(m) for m in StatusText().messages(mavlink2.MAV_SEVERITY_INFO, text)]
    pieces = [m.text.decode("utf-8") for m in msgs]  # each chunk is whole UTF-8 on its own
    assert all(len(m.text) <= CHUNK_BYTES for m in msgs)
    assert "".join(pieces) == line
