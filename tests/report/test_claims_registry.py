"""The claims registry: typed claims, one table, counts by kind."""
import pytest

from microrheology.report import claims
from microrheology.report.claims.registry import Claim, Part, claims_table, collect, count_macros


def claim(key, verdict="yes", kind=claims.PAPER, part="A"):
    return Claim(key, part, "Fig.~1", "words", "1", verdict, "rule", kind)


def test_a_verdict_must_fit_its_kind():
    claim("a", "note", claims.OWN)
    claim("b", "error", claims.PRINTED)
    with pytest.raises(ValueError, match="verdict"):
        claim("c", "note", claims.PAPER)  # a claim of the paper is judged, never just noted
    with pytest.raises(ValueError, match="verdict"):
        claim("d", "no", claims.PRINTED)  # a typo is an error of the text, not a contradicted claim
    with pytest.raises(ValueError, match="kind"):
        claim("e", "yes", "other")


def test_collect_runs_the_parts_in_order_and_stands_in_for_missing_data():
    parts = [Part("model", lambda c: [claim("m1")], needs_data=False),
             Part("data", lambda c: [claim("d1", part="data"), claim("d2", "no", part="data")])]
    assert [c.key for c in collect(parts, object())] == ["m1", "d1", "d2"]
    no_data = collect(parts, None)
    assert [c.key for c in no_data] == ["m1", "data.no-data"] and no_data[1].verdict == "open"
    with pytest.raises(ValueError, match="repeat"):
        collect(parts + parts[:1], object())


def test_table_and_counts_separate_the_kinds():
    rows = [claim("a"), claim("b", "no"), claim("c", "partly", part="B"), claim("d", "note", claims.OWN, "B"),
            claim("e", "no", claims.OWN, "B"), claim("f", "error", claims.PRINTED, "B")]
    n = count_macros(rows)
    assert (n["ClaimsPaperTotal"], n["ClaimsPaperYes"], n["ClaimsPaperNo"], n["ClaimsPaperPartly"],
            n["ClaimsPaperOpen"]) == (3, 1, 1, 1, 0)
    assert (n["ClaimsOwnTotal"], n["ClaimsOwnNote"], n["ClaimsOwnNo"]) == (2, 1, 1)
    assert n["ClaimsPrintedTotal"] == 1 and "ClaimsPrintedError" not in n
    text = claims_table(rows)
    assert text.count(r"\multicolumn{5}{l}") == 2  # one header line per part
    assert r"\emph{own:} Fig.~1 & words & 1 & \textbf{note} & rule\\" in text
    assert r"\emph{text:} Fig.~1" in text


def test_the_registry_has_one_part_per_part_of_the_paper():
    assert [p.name for p in claims.PARTS] == ["Schematic model", "Kinetic theory", "Fits", "Simulated curves",
                                              "Large forces", "Host drift and box size"]
    assert [p.needs_data for p in claims.PARTS] == [False, False, True, True, True, True]


def test_claims_on_the_reconstruction_are_counted_apart():
    rows = [Claim("a", "A", "w", "x", "1", "no", "r"),
            Claim("b", "A", "w", "x", "1", "yes", "r", basis="reconstructed"),
            Claim("c", "A", "w", "x", "1", "open (at the threshold)", "r"),
            Claim("d", "A", "w", "x", "1", "error", "r", claims.PRINTED)]
    n = count_macros(rows)
    assert (n["ClaimsPaperTotal"], n["ClaimsOwnReasonTotal"], n["ClaimsOwnReasonNo"], n["ClaimsReconstructedYes"],
            n["ClaimsPaperAtThreshold"], n["ClaimsPrintedTotal"]) == (3, 2, 1, 1, 1, 1)
    text = claims_table(rows)
    assert "(reconstructed Eq.~(2))" in text and "(at the thres\\-hold)" in text
    with pytest.raises(ValueError, match="reconstruction"):
        Claim("e", "A", "w", "x", "1", "note", "r", claims.OWN, basis="reconstructed")
    with pytest.raises(ValueError, match="basis"):
        Claim("f", "A", "w", "x", "1", "yes", "r", basis="other")


def test_a_control_character_in_a_field_is_an_unescaped_backslash():
    with pytest.raises(ValueError, match="control character"):
        Claim("g", "A", "w", "x", "on \texttt{printed}", "yes", "r")  # "\t" became a tab
