"""``python -m microrheology simulate``: one event-driven run, summary as JSON."""
from __future__ import annotations

import json
import math

from microrheology.provenance import to_json


def _driving(text: str):
    if text == "auto":
        return "auto"
    try:
        return float(text)
    except ValueError:
        raise ValueError(f"driving-temperature must be 'auto' or a number > 0, got {text!r}") from None


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "simulate", help="event-driven simulation of the driven granular fluid with a pulled intruder",
        description="One event-driven run of the paper's Eq. (1): bidisperse inelastic hard disks with bare "
                    "friction and random driving, an intruder pulled by a constant force. Prints the summary "
                    "(or one JSON line); with --out also writes OUT.npz and OUT.json, checkpointing to "
                    "OUT.checkpoint.npz, which a rerun resumes. Units: R_s = m_s = 1, T = 1 at F_ex = 0. "
                    "Inputs are checked before anything is computed (exit code 2).")
    p.add_argument("--packing-fraction", type=float, required=True, help="phi, every disk counted")
    p.add_argument("--restitution", type=float, required=True, help="normal restitution eps in [0, 1]")
    p.add_argument("--bare-friction", type=float, required=True, help="zeta0 >= 0 (0: no friction, no driving)")
    p.add_argument("--driving-temperature", type=str, default="auto", help="'auto' (T = 1 at F = 0) or T_dr")
    p.add_argument("--pulling-force", type=float, default=0.0,
                   help="F_ex on the intruder along +x (negative: along -x, e.g. -5 or --pulling-force=-5)")
    p.add_argument("--particles", type=int, default=1000, help="number of disks, intruder included")
    p.add_argument("--small-fraction", type=float, default=0.5, help="fraction of small host disks")
    p.add_argument("--no-intruder", action="store_true", help="host only")
    p.add_argument("--duration", type=float, default=100.0, help="measured time")
    p.add_argument("--equilibration", type=float, default=50.0, help="time before measuring")
    p.add_argument("--seed", type=int, default=0,
                   help="random seed, an integer in [0, 2**64): same seed and parameters, same run")
    p.add_argument("--kick-interval", type=float, default=None, help="OU kick period (default 0.02)")
    p.add_argument("--out", type=str, default=None, help="write OUT.npz and OUT.json (checkpoint OUT.checkpoint.npz)")
    p.add_argument("--restart", action="store_true",
                   help="discard OUT.checkpoint.npz (e.g. a truncated one) instead of resuming from it")
    p.add_argument("--json", action="store_true", help="print the summary as one JSON line (last line of stdout)")
    p.set_defaults(func=run)


KEYS = ("particles", "simulated_time", "collisions", "kicks", "wall_seconds", "collisions_per_second",
        "temperature", "compressibility_factor", "collision_rate_per_particle", "intruder_velocity",
        "intruder_velocity_error", "friction", "friction_error", "tc_collisions", "max_overlap", "psi6")


def run(args) -> int:
    from microrheology.simulator import SimulationParameters, simulate

    for name in ("packing_fraction", "restitution", "bare_friction", "pulling_force", "small_fraction",
                 "duration", "equilibration"):
        v = getattr(args, name)
        if not math.isfinite(v):
            raise ValueError(f"{name.replace('_', '-')} must be finite, got {v}")
    kw = {}
    if args.kick_interval is not None:
        kw["kick_interval"] = args.kick_interval
    params = SimulationParameters(
        packing_fraction=args.packing_fraction, restitution=args.restitution, bare_friction=args.bare_friction,
        driving_temperature=_driving(args.driving_temperature), pulling_force=args.pulling_force,
        particles=args.particles, small_fraction=args.small_fraction, intruder=not args.no_intruder,
        duration=args.duration, equilibration=args.equilibration, seed=args.seed, **kw)
    result = simulate(params, out=args.out, restart=getattr(args, "restart", False))
    s = result.summary
    if args.json:
        record = {k: s[k] for k in KEYS} | {k: v for k, v in s.items() if k not in KEYS and k != "provenance"}
        print(json.dumps(json.loads(to_json(record))))
    else:
        for k in KEYS:
            print(f"{k:32s} {s[k]}")
    return 0
