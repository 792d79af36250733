"""Floor 1, read: text to located data and SI values (YAML with positions, units, expressions, CSV).

Imports nothing of netsim but `netsim.errors`.
"""
