"""The MAVLink 2 signing key of ``--signing-key FILE``: 32 bytes, written as 64 hex digits."""

from __future__ import annotations

from pathlib import Path

from smoothflight.errors import RuleError
from smoothflight.user_files import read_user_text

__all__ = ["KEY_BYTES", "SigningKeyError", "load_signing_key"]

KEY_BYTES = 32
"""The specification's secret key length."""


class SigningKeyError(RuleError):
    """A signing key file that is missing, unreadable or not 64 hex digits."""


def load_signing_key(path: str | Path) -> bytes:
    """The key in ``path`` (hex, surrounding white space allowed), or a SigningKeyError naming the file."""
    text = read_user_text(path, SigningKeyError, "signing key", 4096).strip()
    try:
        key = bytes.fromhex(text)
    except ValueError:
        key = b""
    if len(key) != KEY_BYTES:
        rule = f"must hold {2 * KEY_BYTES} hex digits (a {KEY_BYTES}-byte secret key)"
        raise SigningKeyError(str(path), rule)
    return key
