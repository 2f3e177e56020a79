"""The simulation campaign behind Figs. 2, 3 and the claims table.

``tasks``  a state point as a content-keyed task, its cache (``load_valid``), running sweeps on a
           process pool or a Dask cluster;
``plan``   the named sweeps (which state points, how long, how many seeds) and how far they are;
``tables`` the committed friction and correlator tables reduced from the cached runs, checksums;
``point``  the main sweep's host state point (phi 0.8, zeta0 1), read by the sweeps, tables and fits;
``verify`` re-simulating cached runs with their own seed, replacing the irreproducible ones.
"""
