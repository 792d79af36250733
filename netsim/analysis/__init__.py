"""Floor 4, analysis: exact transfer functions, frequency responses, modes, symbolic G(s).

Imports the engine and below.
"""
