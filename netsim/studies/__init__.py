"""Floor 6, studies: measured data, fitting, parameter sweeps, ride comfort, and the
value parsers their options share.
"""
