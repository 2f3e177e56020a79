"""``python -m microrheology simulate``: one event-driven run, summary as JSON."""
from __future__ import annotations

import json
import math
import sys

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
    p.add_argument("--out", type=str, default=None,
                   help="write OUT.npz and OUT.json (together or not at all; checkpoint OUT.checkpoint.npz); "
                        "if they hold this run already, say 'complete' and do nothing (see --force)")
    p.add_argument("--force", action="store_true", help="recompute a run whose --out is complete, overwriting it")
    p.add_argument("--restart", action="store_true",
                   help="discard OUT.checkpoint.npz (e.g. a truncated one) instead of resuming from it")
    p.add_argument("--checkpoint-seconds", type=float, default=None, metavar="S",
                   help="with --out: seconds between checkpoints (default 60, or $MICRORHEOLOGY_CHECKPOINT_SECONDS; "
                        "0: after every chunk)")
    p.add_argument("--json", action="store_true",
                   help="print the summary as one JSON line (last line of stdout), with the engine fingerprint, "
                        "simulator version and git commit that made it")
    p.set_defaults(func=run)


KEYS = ("particles", "simulated_time", "collisions", "kicks", "wall_seconds", "collisions_per_second",
        "temperature", "compressibility_factor", "collision_rate_per_particle", "intruder_velocity",
        "intruder_velocity_error", "friction", "friction_error", "tc_collisions", "max_overlap", "psi6")


#: the ``SimulationParameters`` fields this command line sets; an error offers no change to the others
FLAGGED = frozenset({"packing_fraction", "restitution", "bare_friction", "driving_temperature", "pulling_force",
                     "particles", "small_fraction", "intruder", "duration", "equilibration", "seed", "kick_interval"})


def run(args) -> int:
    import dataclasses

    from microrheology.simulator import simulate

    params = parameters(args)
    params.validate(fixed={f.name for f in dataclasses.fields(params)} - FLAGGED)
    check_out_flags(args)
    if args.out is not None and not args.force:
        done = finished(args.out, params)
        if done is not None:
            print(f"simulate: {args.out}.npz and {args.out}.json are complete (this run); nothing to do "
                  "(--force recomputes it)", file=sys.stderr)
            show(done, args.json)
            return 0
    result = simulate(params, out=args.out, restart=args.restart, checkpoint_seconds=args.checkpoint_seconds)
    show(result.summary, args.json)
    return 0


def check_out_flags(args) -> None:
    """The flags that act on --out's files need --out, and --checkpoint-seconds is a number of
    seconds, checked before --out's completeness (``--checkpoint-seconds -1`` was accepted on a
    complete --out, refused on a fresh one) or any work."""
    from microrheology.simulator.outputs import checkpoint_period

    given = {"--force": args.force, "--restart": args.restart,
             "--checkpoint-seconds": args.checkpoint_seconds is not None}
    for flag, on in given.items():
        if on and args.out is None:
            raise ValueError(f"{flag} needs --out: it acts on OUT.npz, OUT.json and OUT.checkpoint.npz, and "
                             "without --out nothing is written; add --out OUT or drop the flag")
    if args.out is not None:
        checkpoint_period(args.checkpoint_seconds)


def parameters(args):
    """The ``SimulationParameters`` of the command line (not yet validated)."""
    from microrheology.simulator import SimulationParameters

    for name in ("packing_fraction", "restitution", "bare_friction", "pulling_force", "small_fraction",
                 "duration", "equilibration"):
        v = getattr(args, name)
        if not math.isfinite(v):
            raise ValueError(f"{name.replace('_', '-')} must be finite, got {v}")
    kw = {}
    if args.kick_interval is not None:
        kw["kick_interval"] = args.kick_interval
    return SimulationParameters(
        packing_fraction=args.packing_fraction, restitution=args.restitution, bare_friction=args.bare_friction,
        driving_temperature=_driving(args.driving_temperature), pulling_force=args.pulling_force,
        particles=args.particles, small_fraction=args.small_fraction, intruder=not args.no_intruder,
        duration=args.duration, equilibration=args.equilibration, seed=args.seed, **kw)


def finished(out: str, params) -> dict | None:
    """The summary in OUT.json if OUT.npz and OUT.json hold the run ``params`` (None if they are
    not both there); a finished run with other parameters is an error (``--force`` overwrites)."""
    from pathlib import Path

    stem = Path(out)
    npz, meta = stem.with_name(stem.name + ".npz"), stem.with_name(stem.name + ".json")
    if not (npz.is_file() and meta.is_file()):
        return None
    try:
        summary = json.loads(meta.read_text())
        made = summary["provenance"]
    except (OSError, ValueError, KeyError, TypeError):
        return None  # unreadable: recomputed
    if made.get("parameters") != json.loads(to_json(params.to_dict())) or made.get("seed") != params.seed:
        raise ValueError(f"out: {meta} holds a finished run with other parameters; choose another --out, "
                         "or --force to overwrite it")
    return summary


def show(summary: dict, as_json: bool) -> None:
    """Print the summary (``KEYS`` first), or one JSON line with the engine that made it."""
    made = summary.get("provenance", {})
    engine = {"engine_fingerprint": made.get("engine_fingerprint"),
              "simulator_version": made.get("simulator_version"),
              "git_commit": (made.get("git") or {}).get("commit"), "git_dirty": (made.get("git") or {}).get("dirty")}
    if as_json:
        record = {k: summary[k] for k in KEYS} | {k: v for k, v in summary.items() if k not in KEYS and k != "provenance"}
        print(json.dumps(json.loads(to_json(record | engine))))
    else:
        for k in KEYS:
            print(f"{k:32s} {summary[k]}")
        for k, v in engine.items():
            print(f"{k:32s} {v}")
