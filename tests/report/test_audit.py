"""The provenance audit counts records by engine and tree, and verdicts where they belong."""
import math

from microrheology.report import audit


def _rec(key, engine=None, dirty=False, replaces=None):
    r = {"key": key, "git": {"dirty": dirty}}
    if engine:
        r["engine_fingerprint"] = engine
    if replaces:
        r["replaces"] = replaces
    return r


RECORDS = [
    _rec("a"), _rec("b"), _rec("c", dirty=True),
    _rec("d", "e" * 16, replaces={"engine_fingerprint": None, "git": {"dirty": True}, "verdict": "consistent",
                                  "z": 1.5}),
    _rec("e", "e" * 16, replaces={"engine_fingerprint": None, "git": {"dirty": True}, "verdict": "inconsistent",
                                  "z": -3.5}),
]
VERIFICATION = {
    "a": {"key": "a", "verdict": "bit-identical", "replaced": "False", "wall_seconds": "2.0"},
    "d": {"key": "d", "verdict": "consistent", "replaced": "True", "wall_seconds": "3600"},
    "e": {"key": "e", "verdict": "inconsistent", "replaced": "True", "wall_seconds": "1800"},
}


def test_rows_group_by_engine_and_tree_and_put_verdicts_of_replacements_on_the_old_records():
    rows = audit.audit_rows(RECORDS, VERIFICATION)
    by = {(r["kind"], r["engine"], r["tree"]): r for r in rows}
    assert by[("current", "unrecorded", "clean")]["records"] == 2
    assert by[("current", "unrecorded", "clean")]["bit-identical"] == 1
    assert by[("current", "unrecorded", "dirty")]["records"] == 1
    new = by[("current", "e" * 16, "clean")]
    assert new["records"] == 2 and sum(new[v] for v in audit.VERDICTS) == 0  # their verdicts are the old ones'
    old = by[("replaced", "unrecorded", "dirty")]
    assert (old["records"], old["consistent"], old["inconsistent"]) == (2, 1, 1)
    assert [r["kind"] for r in rows] == ["current"] * 3 + ["replaced"]
    table = audit.audit_table(rows)
    assert table.count(r"\\") >= 6 and "replaced records" in table


def test_numbers():
    n = audit.audit_numbers(RECORDS, VERIFICATION)
    assert (n["AuditRecords"], n["AuditReplaced"], n["AuditReplacedConsistent"],
            n["AuditReplacedInconsistent"]) == (5, 2, 1, 1)
    assert n["AuditReplacedRmsZ"] == f"{math.sqrt((1.5**2 + 3.5**2) / 2):.2f}" and n["AuditReplacedMaxZ"] == "3.50"
    assert n["AuditReplacedHours"] == "1.50" and n["AuditVerified"] == 1 and n["AuditBitIdentical"] == 1
    assert n["AuditDirtyLeft"] == 1
    assert list(n) == list(audit.AUDIT_NUMBERS.names)
