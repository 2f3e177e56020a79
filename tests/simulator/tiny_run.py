"""A tiny run (30 disks, 2 time units) for the tests of input checks: its parameters and command line."""

TINY = dict(packing_fraction=0.3, restitution=0.9, bare_friction=1.0, driving_temperature=1.0,
            force=5.0, particles=30, duration=2.0, equilibration=0.5, seed=1)
CLI_TINY = ["simulate", "--packing-fraction", "0.3", "--restitution", "0.9", "--bare-friction", "1",
            "--driving-temperature", "1", "--force", "5", "--particles", "30", "--duration", "2",
            "--equilibration", "0.5", "--seed", "1"]
