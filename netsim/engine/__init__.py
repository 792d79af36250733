"""Floor 3, engine: topology, MNA assembly, exact reduction, the transient integrators.

Knows element kinds, never element type names. Imports `model`, `read`, `errors`.
"""
