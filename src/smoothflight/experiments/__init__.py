"""The paper's §7 campaign: scenarios × configurations × wind seeds, run on local processes or a
Dask cluster, cached per run, summarised as metrics.csv, figures like Figs. 6–18, and a report
that checks each claim of §7."""

__all__ = [
    "cache",
    "campaign",
    "claims",
    "document",
    "figures",
    "flight",
    "progress",
    "quantities",
    "record",
    "report",
    "runner",
    "scenarios",
    "table",
]
"""The public modules (``from smoothflight.experiments import *`` imports them)."""
