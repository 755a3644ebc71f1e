"""The interactive viewer: flight logs and telemetry logs drawn as one self-contained plotly page
(the 3-D path, a time slider moving the vehicle, linked time plots)."""

__all__ = ["drawing", "figure", "page", "scene", "sources", "timeline", "tlog", "track"]
"""The public modules."""
