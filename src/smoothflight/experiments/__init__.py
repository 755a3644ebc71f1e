"""The paper's §7 campaign: scenarios × configurations × wind seeds, run on local processes or a
Dask cluster, cached per run, summarised as metrics.csv, figures like Figs. 6–18, and a report
that checks each claim of §7; and Monte Carlo studies of one mission (``montecarlo``): many runs
with drawn winds and parameters, summarised as runs.csv and the spread of every figure."""

__all__ = [
    "cache",
    "campaign",
    "claims",
    "document",
    "draws",
    "figures",
    "flight",
    "montecarlo",
    "outcomes",
    "progress",
    "quantities",
    "record",
    "report",
    "runner",
    "runs_csv",
    "scenarios",
    "summary",
    "table",
]
"""The public modules (``from smoothflight.experiments import *`` imports them)."""
