"""Floor 5, analogies: the dual network of another domain (mobility/impedance), the
planar dual, and `compare`.
"""
