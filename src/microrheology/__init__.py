"""Active microrheology of driven granular particles.

Three parts, little glue:

* ``kinetic``      -- kinetic theory of the low-density, large-force limit (paper Sec. III);
* ``mct``          -- schematic mode-coupling solver (F12 host + complex probe correlator);
* the simulator    -- event-driven 2D inelastic hard disks with a pulled intruder.

Units follow the paper: R_s = m_s = 1, T = 1 at F_ex = 0, bare friction zeta0 = 1 unless stated.
"""

__version__ = "0.1.0"
