"""Public API (README): `from netsim.compare import compare` compares two networks' probes.
The comparison lives in `netsim.analogies.compare`, its plot in `netsim.report.compare_plot`."""
from .analogies.compare import compare  # noqa: F401
from .report.compare_plot import plot_comparison  # noqa: F401

__all__ = ["compare", "plot_comparison"]
