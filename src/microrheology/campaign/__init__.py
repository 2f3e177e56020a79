"""The simulation campaign behind Figs. 2, 3 and the claims table.

``point``     the state point (``StatePoint``: the six keys of a friction.csv row) and the main
              sweep's host (phi 0.8, zeta0 1);
``tasks``     a run as a content-keyed task, its cache (``load_valid``, locks, claims), the runner;
``executors`` a local process pool or a Dask cluster's executor;
``sweep``     running a sweep's tasks on an executor, cached ones skipped;
``plan``      the named sweeps (which state points, how long, how many seeds);
``status``    how far the plan is: runs and CPU hours (the cost model, ``simulator.cost``), errors;
``tables``    the committed friction, runs and correlator tables reduced from the cached runs;
``rows``      the tables' columns and typed rows, read back;  ``checksums``  data/SHA256SUMS and the
              check of the tables' inputs against what was committed;
``verify``    re-simulating cached runs with their own seed, replacing the irreproducible ones;
``workflow``  run, status, prune, tables, verify as functions (the CLI calls them).
"""
