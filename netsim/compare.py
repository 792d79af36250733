"""Public API (README): `from netsim.compare import compare` compares two networks' probes.
The code lives in `netsim.analogies.compare`."""
from .analogies.compare import compare, plot_comparison  # noqa: F401

__all__ = ["compare", "plot_comparison"]
