"""The ``smoothflight`` command: one module per sub-command."""

__all__ = [
    "bench_cmd",
    "campaign_cmd",
    "check_cmd",
    "convert_cmd",
    "design_cmd",
    "examples_cmd",
    "fault_args",
    "faults_cmd",
    "fly_cmd",
    "main",
    "mission_args",
    "plan_cmd",
    "plan_plot",
    "render_cmd",
    "smoothing_args",
    "trim_cmd",
    "values",
    "vehicle_args",
]
"""The public modules (``from smoothflight.cli import *`` imports them)."""
