"""smoothflight: trajectory smoothing and transition management for a small autonomous helicopter.

The layers follow ``ARCHITECTURE.md``: mission → trajectory → fsm → control → plant, with the
simulator, experiments and the command line on top.
"""

__version__ = "0.1.0"
