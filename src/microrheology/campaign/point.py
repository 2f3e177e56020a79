"""The host state point of the paper's main sweep (Figs. 2 and 3): phi = 0.8, zeta0 = 1.

Every sweep but ``density`` (other phi) and ``bare_friction`` (other zeta0) runs at it; the
sweeps (``plan``), the correlator table (``tables``), the correlator fits (``fit``) and the claims
read it from here. The number of disks of the main sweep is ``plan.FULL.particles``.
"""
PACKING_FRACTION = 0.8
BARE_FRICTION = 1.0
