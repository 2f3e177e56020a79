"""The provenance audit of the committed campaign: its records by the engine that made them and
whether the tree was clean, how many were re-simulated (``campaign --verify``) and with what
verdict, and the records replaced by their re-simulation (``--verify --replace``, which keeps the
old record's engine, tree, friction and verdict in ``replaces``).

``records`` are the valid records of the plan (``claims.campaign_records``), ``verification``
the rows of ``verification.csv`` by key (``campaign.verify.read_verification``).
"""
from __future__ import annotations

import math

from microrheology.campaign import reader as campaign_data
from microrheology.report import latex

AUDIT_NUMBERS = latex.MacroFile(
    ("AuditRecords", "AuditReplaced", "AuditReplacedConsistent", "AuditReplacedInconsistent",
     "AuditReplacedRmsZ", "AuditReplacedMaxZ", "AuditReplacedHours", "AuditVerified",
     "AuditBitIdentical", "AuditDirtyLeft"))
VERDICTS = ("bit-identical", "consistent", "inconsistent", "differs")


def _engine(record: dict) -> str:
    return record.get("engine_fingerprint") or "unrecorded"


def _tree(git: dict | None) -> str:
    return {True: "dirty", False: "clean"}.get(campaign_data.dirty_flag(git), "unknown")


def audit_rows(records: list[dict], verification: dict[str, dict]) -> list[dict]:
    """One row per (engine, tree) of the records as they are now, with the verdicts of their own
    verification (not of a record they replaced); then one row per (engine, tree) of the replaced
    records, with the verdicts of the comparison that replaced them."""
    groups: dict[tuple, dict] = {}

    def row(kind, engine, tree):
        return groups.setdefault((kind, engine, tree), {"kind": kind, "engine": engine, "tree": tree,
                                                         "records": 0, **{v: 0 for v in VERDICTS}})

    for r in records:
        g = row("current", _engine(r), _tree(r.get("git")))
        g["records"] += 1
        v = verification.get(r["key"])
        if v is not None and v.get("replaced") != "True":
            g[v["verdict"]] += 1
        old = r.get("replaces")
        if old is not None:
            h = row("replaced", old.get("engine_fingerprint") or "unrecorded", _tree(old.get("git")))
            h["records"] += 1
            h[old["verdict"]] += 1
    return sorted(groups.values(), key=lambda g: (g["kind"] != "current", g["engine"], g["tree"]))


def audit_table(rows: list[dict]) -> str:
    """The audit as a LaTeX table (engine fingerprints shortened to 8 hex digits)."""
    lines, kind = [], None
    for g in rows:
        if g["kind"] != kind:
            kind = g["kind"]
            label = "records now" if kind == "current" else "replaced records (before replacement)"
            lines.append(("\\midrule " if lines else "") + rf"\multicolumn{{7}}{{l}}{{\emph{{{label}}}}}\\")
        verified = sum(g[v] for v in VERDICTS)
        engine = g["engine"] if g["engine"] == "unrecorded" else g["engine"][:8]
        lines.append(f"{latex.tt(engine)} & {g['tree']} & {g['records']} & {verified} & "
                     f"{g['bit-identical']} & {g['consistent']} & {g['inconsistent'] + g['differs']}\\\\")
    header = (r"engine & tree & records & re-simulated & bit-identical & consistent & inconsistent")
    return latex.booktabs("llrrrrr", header, lines)


def audit_numbers(records: list[dict], verification: dict[str, dict]) -> dict:
    """Macros for the text: counts, the z of the replaced records (rms, largest |z|) and the CPU
    hours their re-simulation took, and how many dirty-tree records are left."""
    replaced = [r["replaces"] for r in records if r.get("replaces") is not None]
    zs = [z for o in replaced if (z := o.get("z")) is not None and math.isfinite(z)]
    hours = sum(float(v["wall_seconds"]) for v in verification.values() if v.get("replaced") == "True") / 3600
    own = [v for k, v in verification.items() if v.get("replaced") != "True"]
    return {
        "AuditRecords": len(records),
        "AuditReplaced": len(replaced),
        "AuditReplacedConsistent": sum(o["verdict"] == "consistent" for o in replaced),
        "AuditReplacedInconsistent": sum(o["verdict"] in ("inconsistent", "differs") for o in replaced),
        "AuditReplacedRmsZ": f"{math.sqrt(sum(z * z for z in zs) / len(zs)):.2f}" if zs else "--",
        "AuditReplacedMaxZ": f"{max(abs(z) for z in zs):.2f}" if zs else "--",
        "AuditReplacedHours": f"{hours:.2f}",
        "AuditVerified": len(own),
        "AuditBitIdentical": sum(v["verdict"] == "bit-identical" for v in own),
        "AuditDirtyLeft": sum(_tree(r.get("git")) == "dirty" for r in records),
    }
