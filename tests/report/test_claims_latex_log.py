"""The build's rule for the claims table: no overfull hbox over OVERFULL_MAX_PT between its log markers."""
import importlib.util

from microrheology.paths import REPO_ROOT


def load():
    spec = importlib.util.spec_from_file_location("check_latex_log", REPO_ROOT / "tools" / "check_latex_log.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_overfull_boxes_count_inside_the_claims_table_only():
    check = load()
    log = ("Overfull \\hbox (5.0pt too wide) in paragraph at lines 3--4\n"  # before the table: not this rule
           f"{check.CLAIMS_BEGIN}\nOverfull \\hbox (0.4pt too wide) in paragraph at lines 9--9\n"
           "Overfull \\hbox (8.25pt too wide) in paragraph at lines 12--12\n"
           f"{check.CLAIMS_END}\n")
    assert check.claims_table_overfull(log) == ["claims table: Overfull \\hbox (8.25pt"
                                                " too wide) in paragraph at lines 12--12"]
    assert check.claims_table_overfull(log.replace("8.25pt", "0.9pt")) == []
    assert check.claims_table_overfull("Overfull \\hbox (9pt too wide)\n") == []


def test_the_claims_section_writes_the_markers_around_the_table():
    check = load()
    text = (REPO_ROOT / "paper" / "sections" / "claims.tex").read_text()
    begin, table, end = (text.index(f"\\typeout{{{check.CLAIMS_BEGIN}}}"), text.index("generated/claims_table.tex"),
                         text.index(f"\\typeout{{{check.CLAIMS_END}}}"))
    assert begin < table < end
