"""The MAVLink 2 side of ``smoothflight serve``: links, streams, commands, the mission and
parameter micro-services, signing, the vehicle loop.

Above ``sim`` (it serves ``sim.live.LiveVehicle``), below ``bench`` and ``cli``; pymavlink does the
protocol (message classes, framing, CRC, signing).
"""
