"""Floor 1, read: text to located data and SI values (YAML with positions, units, expressions, CSV).

`yamlpos` (YAML with the position of every node), `units` (pint, created lazily: parsing
units, converting to SI) with `si` (SI units of dimensions, the float-range check),
`expr` (the safe expression language: its parser) with `expr_eval` (its evaluation),
`values` (a netlist's values, checked against their units, at their positions),
`spelling` (the did-you-mean hints), `csvio` (the one `name [unit]` CSV dialect).

Imports nothing of netsim but `netsim.errors`.
"""
