"""The flavour every serve test that means the same on both autopilots runs in."""

from __future__ import annotations

import pytest

FLAVOURS = ("px4", "ardupilot")


@pytest.fixture(params=FLAVOURS)
def flavour(request: pytest.FixtureRequest) -> str:
    """``serve --flavour``: PX4, or ArduPilot Copter."""
    return str(request.param)
