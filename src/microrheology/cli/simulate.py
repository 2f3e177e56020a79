"""``python -m microrheology simulate``: one event-driven run, summary as JSON."""
from __future__ import annotations

import argparse
import json
import sys

from microrheology.provenance import to_json


def _driving(text: str):
    """The driving temperature's text as a value: 'auto' or a number; any other text is left to
    ``validate``, the one check of it (one line naming driving_temperature)."""
    if text == "auto":
        return "auto"
    try:
        return float(text)
    except ValueError:
        return text


#: flags renamed when the force became ``--force``: the old spelling -> what it is now (argparse's
#: one-line error naming it, never a run)
RENAMED = {"--pulling-force": "--force (the pulling force)"}
#: ``--force`` without a value, once "recompute a complete --out", now argparse's missing value:
#: what to write instead (``_name_the_overwrite``)
OVERWRITE_HINT = ("--force takes the pulling force (e.g. --force 5); to recompute a complete --out, "
                  "overwriting it, write --overwrite")


class _Renamed(argparse.Action):
    """A flag that was renamed (``RENAMED``): argparse's one-line error, naming what it is now."""

    def __call__(self, parser, namespace, values, option_string=None):
        parser.error(f"{option_string} is now {RENAMED[option_string]}")


def _name_the_overwrite(parser) -> None:
    """``--force`` without a value (the overwrite before it took the pulling force) is argparse's
    "expected one argument" error, with what to write now (``OVERWRITE_HINT``)."""
    plain = parser.error

    def error(message):
        plain(f"{message}: {OVERWRITE_HINT}" if message == "argument --force: expected one argument" else message)

    parser.error = error


def add_input_flags(p) -> None:
    """One flag per ``SimulationParameters`` input with ``Input.flag`` (the parameter table in
    ``simulator.parameters``): --name-with-dashes, its type, default, unit, range and help."""
    from microrheology.simulator.parameters import INPUTS, SimulationParameters

    defaults = SimulationParameters()
    for name, inp in INPUTS.items():
        if not inp.flag:
            continue
        flag, default = "--" + name.replace("_", "-"), getattr(defaults, name)
        unit = f" [{inp.unit}]" if inp.unit else ""
        if inp.kind == "bool":  # True by default: --no-NAME switches it off
            p.add_argument(f"--no-{name.replace('_', '-')}" if default else flag, dest=name,
                           action="store_false" if default else "store_true", help=inp.help)
        elif inp.kind == "names":
            from microrheology.simulator.measurements import OPTIONAL

            p.add_argument(flag, dest=name, action="append", default=None, choices=OPTIONAL, metavar="NAME",
                           help=f"{inp.help}: one of {', '.join(OPTIONAL)}")
        else:
            kind = {"float": float, "int": int, "temperature": str}[inp.kind]  # a temperature: parameters()
            span = f", in {inp.range_text()}" if inp.kind != "temperature" else ""
            p.add_argument(flag, dest=name, type=kind, required=inp.required,
                           default=None if inp.required else default,
                           help=f"{inp.help}{unit}{span}" + ("" if inp.required else f" (default {default})"))


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "simulate", help="event-driven simulation of the driven granular fluid with a pulled intruder",
        description="One event-driven run of the paper's Eq. (1): bidisperse inelastic hard disks with bare "
                    "friction and random driving, an intruder pulled by a constant force. Prints the summary "
                    "(or one JSON line); with --out also writes OUT.npz and OUT.json, checkpointing to "
                    "OUT.checkpoint.npz, which a rerun resumes. Units: R_s = m_s = 1, T = 1 at F_ex = 0. "
                    "Inputs are checked before anything is computed (exit code 2).")
    add_input_flags(p)
    for old in RENAMED:
        p.add_argument(old, action=_Renamed, nargs="?", help=argparse.SUPPRESS)
    _name_the_overwrite(p)
    p.add_argument("--out", type=str, default=None,
                   help="write OUT.npz and OUT.json (together or not at all; checkpoint OUT.checkpoint.npz); "
                        "if they hold this run already, say 'complete' and do nothing (see --overwrite)")
    p.add_argument("--overwrite", action="store_true",
                   help="recompute a run whose --out is complete, overwriting it")
    p.add_argument("--restart", action="store_true",
                   help="discard OUT.checkpoint.npz (e.g. a truncated one) instead of resuming from it")
    p.add_argument("--checkpoint-seconds", type=float, default=None, metavar="S",
                   help="with --out: seconds between checkpoints (default 60, or $MICRORHEOLOGY_CHECKPOINT_SECONDS; "
                        "0: after every chunk)")
    p.add_argument("--json", action="store_true",
                   help="print the summary as one JSON line (last line of stdout), with the engine fingerprint, "
                        "simulator version and git commit that made it")
    p.set_defaults(func=run, sigterm_is_interrupt=True)


KEYS = ("particles", "simulated_time", "collisions", "kicks", "wall_seconds", "collisions_per_second",
        "temperature", "compressibility_factor", "collision_rate_per_particle", "intruder_velocity",
        "intruder_velocity_error", "friction", "friction_error", "tc_collisions", "max_overlap", "psi6")


def run(args) -> int:
    from microrheology.simulator.parameters import INPUTS
    from microrheology.simulator.simulation import check_inputs, run_checked

    needs_out(args)
    # each input checked once, here (``check_inputs``); an error offers only flags
    inputs = check_inputs(parameters(args), out=args.out, checkpoint_seconds=args.checkpoint_seconds,
                          fixed={name for name, inp in INPUTS.items() if not inp.flag})
    if args.out is not None and not args.overwrite:  # read after the checks: --out '' is one line naming out
        done = finished(args.out, inputs.params)
        if done is not None:
            print(f"simulate: {args.out}.npz and {args.out}.json are complete (this run); nothing to do "
                  "(--overwrite recomputes it)", file=sys.stderr)
            show(done, args.json)
            return 0
    result = run_checked(inputs, restart=args.restart)
    show(result.summary, args.json)
    return 0


def needs_out(args) -> None:
    """The flags that act on --out's files need --out (``--checkpoint-seconds 5`` without it
    was accepted without a word)."""
    given = {"--overwrite": args.overwrite, "--restart": args.restart,
             "--checkpoint-seconds": args.checkpoint_seconds is not None}
    for flag, on in given.items():
        if on and args.out is None:
            raise ValueError(f"{flag} needs --out: it acts on OUT.npz, OUT.json and OUT.checkpoint.npz, and "
                             "without --out nothing is written; add --out OUT or drop the flag")


def parameters(args):
    """The ``SimulationParameters`` of the command line (not yet validated: ``validate`` checks each)."""
    from microrheology.simulator.parameters import INPUTS, SimulationParameters

    kw = {name: getattr(args, name) for name, inp in INPUTS.items() if inp.flag}
    kw["measure"] = tuple(kw["measure"] or ())
    kw["driving_temperature"] = _driving(kw["driving_temperature"])
    return SimulationParameters(**kw)


def finished(out: str, params) -> dict | None:
    """The summary in OUT.json if OUT.npz and OUT.json hold the run ``params`` (None if they are
    not both there); a finished run with other parameters is an error (``--overwrite`` overwrites)."""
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
                         "or --overwrite to overwrite it")
    return summary


def show(summary: dict, as_json: bool) -> None:
    """Print the summary (``KEYS`` first), or one JSON line with the engine that made it."""
    made = summary.get("provenance", {})
    engine = {"engine_fingerprint": made.get("engine_fingerprint"),
              "simulator_version": made.get("simulator_version"),
              "git_commit": (made.get("git") or {}).get("commit"), "git_dirty": (made.get("git") or {}).get("dirty")}
    if as_json:
        rest = {k: v for k, v in summary.items() if k not in KEYS and k != "provenance"}
        record = {k: summary[k] for k in KEYS} | rest
        print(json.dumps(json.loads(to_json(record | engine))))
    else:
        for k in KEYS:
            print(f"{k:32s} {summary[k]}")
        for k, v in engine.items():
            print(f"{k:32s} {v}")
