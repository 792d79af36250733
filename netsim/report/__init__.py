"""Floor 7, report: text tables, plots, network drawings, and `check`'s explanation of a netlist.
"""
