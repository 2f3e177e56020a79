"""``python -m microrheology mct-friction``: the schematic-MCT friction curve at any state point.

The friction of the paper's schematic mode-coupling model (Sec. II A, Eq. 6), not of the simulator.
``friction-curve`` is the old name of this subcommand, kept as a deprecated alias.

Writes force, friction zeta/zeta0, velocity v = F/zeta and status ("ok" or "diverged@t=...") for
each force; a divergent point is marked, not fatal. Units: zeta0 = Omega = 1 (paper units).
"""
from __future__ import annotations

import argparse
import csv
import io
import math
import os
import sys

import numpy as np


def parse_forces(text: str) -> np.ndarray:
    """'lo:hi:n' (n log-spaced forces, lo, hi > 0) or a comma-separated list of forces."""
    if ":" in text:
        parts = text.split(":")
        if len(parts) != 3:
            raise ValueError(f"--forces must be LO:HI:N or a comma list, got {text!r}")
        try:
            lo, hi, n = float(parts[0]), float(parts[1]), int(parts[2])
        except ValueError:
            raise ValueError(f"--forces LO:HI:N needs numbers and an integer N, got {text!r}") from None
        if not (math.isfinite(lo) and math.isfinite(hi)) or lo <= 0 or hi < lo or not 1 <= n <= 100000:
            raise ValueError(f"--forces LO:HI:N needs 0 < LO <= HI (finite) and 1 <= N <= 100000, got {text!r}")
        return np.logspace(math.log10(lo), math.log10(hi), n)
    try:
        values = np.array([float(x) for x in text.split(",") if x.strip()])
    except ValueError:
        raise ValueError(f"--forces must be LO:HI:N or a comma list of numbers, got {text!r}") from None
    if values.size == 0 or not np.all(np.isfinite(values)):
        raise ValueError(f"--forces needs at least one finite force, got {text!r}")
    return values


def register(subparsers) -> None:
    from microrheology.mct.equations import CLOSURES, FIGURE_FORMULATION, FORMULATIONS

    for name, deprecated in (("mct-friction", False), ("friction-curve", True)):
        help_ = ("schematic-MCT friction zeta/zeta0 and velocity versus force (the MCT model, not the simulator)"
                 if not deprecated else "deprecated alias of mct-friction")
        p = subparsers.add_parser(name, help=help_, description=__doc__.split("\n")[0])
        p.add_argument("--sigma", type=float, required=True,
                       help="host distance to the transition, in [-1, 10] (< 0 liquid)")
        p.add_argument("--v-a", type=float, required=True, dest="v_a", help="probe-host coupling v_A in [0, 1e6]")
        p.add_argument("--closure", required=True, choices=sorted(CLOSURES),
                       help="; ".join(f"{c.name}: nu_s = {c.text}" for c in CLOSURES.values()))
        p.add_argument("--formulation", default=FIGURE_FORMULATION, choices=sorted(FORMULATIONS),
                       help="probe equation variant (default: real-prefactor-abs, the one Fig. 1 uses; "
                            "'printed' is the paper's Eq. 2 literally, which diverges at many forces)")
        p.add_argument("--forces", default="1e-2:1e4:61", help="LO:HI:N log-spaced, or a comma list (|F| <= 1e8)")
        p.add_argument("--csv", metavar="PATH", help="write the table here (default: stdout)")
        p.add_argument("--plot", metavar="PATH",
                       help="also save a log-log plot, in the format its suffix names (.pdf, .png, .svg, .eps, ...)")
        p.set_defaults(func=run, deprecated_name=name if deprecated else None, sigterm_is_interrupt=True)


def run(args: argparse.Namespace) -> int:
    from microrheology.mct import solve_host
    from microrheology.mct.equations import check_real

    if getattr(args, "deprecated_name", None):
        print(f"{args.deprecated_name}: deprecated name, use 'mct-friction'", file=sys.stderr)

    from microrheology.mct.equations import V_A_MAX, check_closure, check_sigma
    from microrheology.provenance import check_writable

    check_sigma(args.sigma)
    check_real("v_A", args.v_a, lo=0.0, hi=V_A_MAX)
    forces = check_closure(args.closure).check_forces(parse_forces(args.forces), given=args.forces)
    for option in ("csv", "plot"):  # both before computing: a bad plot path must not cost the sweep
        if getattr(args, option) is not None:  # --csv '' is an error, not stdout
            check_writable(getattr(args, option), f"--{option}")
    if args.plot:
        plot_format(args.plot)
        if args.csv is not None and os.path.realpath(args.csv) == os.path.realpath(args.plot):
            raise ValueError(f"--csv and --plot name the same file {args.plot!r}: the plot would replace the table")
    host = solve_host(args.sigma)
    zeta, t_div = curve(args, forces, host)
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["force", "friction", "velocity", "status"])
    for F, z, td in zip(forces, zeta, t_div):
        if np.isnan(td):
            w.writerow([f"{F:.8g}", f"{z:.10g}", f"{F / z:.10g}", "ok"])
        else:
            w.writerow([f"{F:.8g}", "nan", "nan", f"diverged@t={td:.4g}"])
    text = buf.getvalue()
    if args.csv:
        from microrheology.provenance import atomic_write_text
        atomic_write_text(args.csv, text)
    else:
        sys.stdout.write(text)
    n_div = int(np.isnan(zeta).sum())
    if n_div:
        print(f"mct-friction: {n_div} of {forces.size} forces diverged (marked in the table)",
              file=sys.stderr)
    if args.plot:
        _plot(args, forces, zeta)
    return 0


#: a sweep expected to take longer than this (seconds) says so, with progress every PROGRESS_SECONDS
LOUD_SECONDS = 60.0
PROGRESS_SECONDS = 30.0


def curve(args, forces: np.ndarray, host, first: int = 5, chunk: int = 50) -> tuple[np.ndarray, np.ndarray]:
    """``friction_curve`` over ``forces`` in chunks: after the first few forces the measured rate
    gives the cost; a sweep expected to take over LOUD_SECONDS says so on stderr and prints its
    progress every PROGRESS_SECONDS (``--forces 1:1e8:100000`` ran ~20 min without a word). A Ctrl-C
    that numba dropped while it compiled (``interrupts``) is raised between the chunks."""
    import time

    from microrheology import interrupts
    from microrheology.mct import friction_curve

    zeta, t_div = np.empty(forces.size), np.empty(forces.size)
    t0 = last = time.perf_counter()
    loud, i = False, 0
    while i < forces.size:
        j = min(forces.size, i + (first if i == 0 else chunk))
        try:
            interrupts.check()  # one dropped while the host's or the last chunk's kernels compiled
            zeta[i:j], t_div[i:j] = friction_curve(args.sigma, args.v_a, forces[i:j], args.closure,
                                                   args.formulation, host=host, return_status=True)
            interrupts.check()
        except KeyboardInterrupt as exc:  # the one line of ``cli.interrupted``
            exc.interrupted_at = f"force {i + 1}/{forces.size} (F = {forces[i]:.4g})"
            exc.kept = "nothing was written (the table is written at the end); rerun the same command to start again"
            raise
        now, i = time.perf_counter(), j
        eta = (now - t0) / i * (forces.size - i)
        if not loud and now - t0 + eta > LOUD_SECONDS and i < forces.size:
            print(f"mct-friction: {forces.size} forces at {(now - t0) / i:.3g} s each (measured on the first {i}): "
                  f"about {eta / 60:.0f} min more; progress every {PROGRESS_SECONDS:g} s", file=sys.stderr, flush=True)
            loud, last = True, now
        elif loud and now - last >= PROGRESS_SECONDS:
            print(f"mct-friction: {i}/{forces.size} forces, ETA {eta / 60:.1f} min", file=sys.stderr, flush=True)
            last = now
    return zeta, t_div


def plot_format(path: str) -> str:
    """The file format that ``path``'s suffix names, one matplotlib writes (``--plot x.svg`` used
    to write a PDF named .svg); any other suffix is refused before computing."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    formats = FigureCanvasAgg(Figure()).get_supported_filetypes()
    suffix = os.path.splitext(str(path))[1].lower().lstrip(".")
    if suffix not in formats:
        raise ValueError(f"--plot: the suffix of {path!r} must name a format matplotlib writes: "
                         f"{', '.join('.' + f for f in sorted(formats))}")
    return suffix


def _plot(args, forces, zeta) -> None:
    import matplotlib
    matplotlib.use("Agg")
    from microrheology.plotting import figure
    from microrheology.provenance import atomic_write_bytes

    fig = figure(2.6)
    ax = fig.add_subplot(111)
    ok = np.isfinite(zeta)
    ax.loglog(forces[ok], zeta[ok], "o-", ms=2)
    if (~ok).any():
        ax.plot(forces[~ok], np.full((~ok).sum(), np.nanmin(zeta) if ok.any() else 1.0), "rx",
                label="diverged")
        ax.legend(frameon=False)
    ax.set_xlabel("$F_{ex}$")
    ax.set_ylabel(r"$\zeta/\zeta_0$")
    ax.set_title(f"sigma={args.sigma:g}, v_A={args.v_a:g}, {args.closure}, {args.formulation}",
                 fontsize=7)
    out = io.BytesIO()
    fig.savefig(out, format=plot_format(args.plot))
    atomic_write_bytes(args.plot, out.getvalue())
