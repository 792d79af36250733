"""Public API (README): `from netsim.dual import build, write` builds and writes the analog of
a network. The code lives in `netsim.analogies.dual`."""
from .analogies.dual import build, write  # noqa: F401

__all__ = ["build", "write"]
