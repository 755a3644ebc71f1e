"""The MAVLink 2 side of the live vehicle: the micro-services a ground station talks to."""
