"""Floor 2, model: the validated Network (library, kinds, elements with ports, probes, waveforms,
sources, analyses and their checks, the JSON Schema, result data).

Imports `netsim.read` and `netsim.errors` only.
"""
