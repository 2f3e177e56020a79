"""The package's shape: no import cycles (function-level imports included), the report, the track
analysis and the notebooks read the campaign through one module, notebooks stay thin."""
from __future__ import annotations

import ast
from pathlib import Path

from microrheology.paths import REPO_ROOT

PACKAGE = REPO_ROOT / "src" / "microrheology"


def module_name(path: Path, package: Path = PACKAGE) -> str:
    parts = path.relative_to(package.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def module_imports(source: str, mod: str, modules, is_pkg: bool = False) -> set[str]:
    """The ``modules`` that the source of module ``mod`` imports anywhere (top level or inside functions)."""
    found = set()
    for node in ast.walk(ast.parse(source)):
        targets = []
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = mod.split(".")[: len(mod.split(".")) - node.level + (1 if is_pkg else 0)]
                stem = ".".join(base + ([node.module] if node.module else []))
            else:
                stem = node.module or ""
            # "from pkg import sub" imports the submodule sub when there is one
            targets = [f"{stem}.{a.name}" if f"{stem}.{a.name}" in modules else stem for a in node.names]
        for t in targets:
            while t and t not in modules:  # a.b.c where a.b is the module
                t = t.rpartition(".")[0]
            if t and t != mod:
                found.add(t)
    return found


def import_graph(package: Path = PACKAGE) -> dict[str, set[str]]:
    """module -> the package modules it imports anywhere in its source (top level or inside functions)."""
    files = {module_name(f, package): f for f in package.rglob("*.py")}
    return {mod: module_imports(f.read_text(), mod, files, f.name == "__init__.py") for mod, f in files.items()}


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan)."""
    index, low, stack, on, out, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_cycle_finder_finds_a_cycle():
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert cycles({"a": {"b"}, "b": set()}) == []


def test_graph_sees_function_level_and_relative_imports(tmp_path):
    pkg = tmp_path / "pkg"
    (pkg / "sub").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "sub" / "__init__.py").write_text("")
    (pkg / "sub" / "a.py").write_text("def f():\n    from .b import g\n")
    (pkg / "sub" / "b.py").write_text("from pkg.sub import a\n")
    g = import_graph(pkg)
    assert g["pkg.sub.a"] == {"pkg.sub.b"} and g["pkg.sub.b"] == {"pkg.sub.a"}
    assert cycles(g) == [["pkg.sub.a", "pkg.sub.b"]]


def test_package_has_no_import_cycle():
    graph = import_graph()
    assert "microrheology.simulator.run" in graph
    assert cycles(graph) == []


#: the one campaign module the report, the track analysis and the notebooks read the campaign
#: through, so that the campaign's internals (plan, tables, tasks, ...) can move without touching them
CAMPAIGN = "microrheology.campaign"
CAMPAIGN_READER = "microrheology.campaign.reader"


def bypasses(graph: dict[str, set[str]], reader: str = CAMPAIGN_READER, campaign: str = CAMPAIGN) -> dict:
    """module -> the modules of ``campaign`` (the package itself included) it imports other than ``reader``."""
    inside = {m: {t for t in ts if (t == campaign or t.startswith(campaign + ".")) and t != reader}
              for m, ts in graph.items()}
    return {m: ts for m, ts in inside.items() if ts}


def test_the_bypass_finder_sees_a_direct_import(tmp_path):
    pkg = tmp_path / "pkg"
    for d in ("campaign", "report"):
        (pkg / d).mkdir(parents=True)
        (pkg / d / "__init__.py").write_text("")
    (pkg / "__init__.py").write_text("")
    (pkg / "campaign" / "plan.py").write_text("")
    (pkg / "campaign" / "reader.py").write_text("from pkg.campaign.plan import FULL\n")
    (pkg / "report" / "good.py").write_text("from pkg.campaign import reader\n")
    (pkg / "report" / "bad.py").write_text("from pkg.campaign import reader\n"
                                           "def f():\n    from ..campaign import plan\n")
    (pkg / "report" / "worse.py").write_text("import pkg.campaign\n")
    g = {m: ts for m, ts in import_graph(pkg).items() if m.startswith("pkg.report")}
    assert bypasses(g, "pkg.campaign.reader", "pkg.campaign") == {"pkg.report.bad": {"pkg.campaign.plan"},
                                                                  "pkg.report.worse": {"pkg.campaign"}}


#: the packages that read the campaign only through ``CAMPAIGN_READER``
READER_ONLY = ("microrheology.report", "microrheology.track")


def test_the_report_and_the_track_read_the_campaign_through_the_reader_only():
    graph = import_graph()
    assert CAMPAIGN_READER in graph and graph["microrheology.report.claims.data"] >= {CAMPAIGN_READER}
    assert graph["microrheology.track.study"] >= {CAMPAIGN_READER}
    inside = {m: ts for m, ts in graph.items() if any(m == p or m.startswith(p + ".") for p in READER_ONLY)}
    assert not bypasses(inside), f"modules importing the campaign past {CAMPAIGN_READER}: {bypasses(inside)}"


def test_the_track_package_only_names_its_modules():
    """track/__init__ holds no concept of its own: it re-exports names its modules define."""
    import microrheology.track as track

    tree = ast.parse((PACKAGE / "track" / "__init__.py").read_text())
    own = [n for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))
           or isinstance(n, ast.Assign) and [t.id for t in n.targets if isinstance(t, ast.Name)] != ["__all__"]]
    assert not own, [ast.unparse(n)[:60] for n in own]
    assert all(getattr(track, n).__module__.startswith("microrheology.track.") for n in track.__all__
               if callable(getattr(track, n)))


def test_the_notebooks_read_the_campaign_through_the_reader_only():
    modules = set(import_graph())
    graph = {f.name: module_imports(f.read_text(), f"analysis.{f.stem}", modules)
             for f in sorted((REPO_ROOT / "analysis").glob("*.py"))}
    assert any(CAMPAIGN_READER in ts for ts in graph.values())
    assert not bypasses(graph), f"notebooks importing the campaign past {CAMPAIGN_READER}: {bypasses(graph)}"


def reader_names(source: str, reader: str = CAMPAIGN_READER) -> set[str]:
    """The names a source reads from ``reader``: attributes of the name it binds the module to
    (``from pkg import reader as r``: ``r.x``) and the names it imports from it."""
    tree = ast.parse(source)
    package, _, leaf = reader.rpartition(".")
    bound, names = set(), set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and not node.level and node.module == reader:
            names |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom) and not node.level and node.module == package:
            bound |= {a.asname or a.name for a in node.names if a.name == leaf}
        elif isinstance(node, ast.Import):
            bound |= {a.asname for a in node.names if a.name == reader and a.asname}
    return names | {n.attr for n in ast.walk(tree) if isinstance(n, ast.Attribute)
                    and isinstance(n.value, ast.Name) and n.value.id in bound}


def test_reader_names_sees_attributes_and_imported_names():
    src = ("from microrheology.campaign import reader as c\nfrom microrheology.campaign.reader import FULL\n"
           "x = c.select(c.read_table(p), force=c.FULL.particles)\nother.plan()\n")
    assert reader_names(src) == {"FULL", "select", "read_table"}
    assert reader_names("import microrheology.campaign.reader as r\nr.plan()\n") == {"plan"}


def test_the_reader_exports_exactly_what_the_report_the_track_and_the_notebooks_read():
    from microrheology.campaign import reader

    files = [*(PACKAGE / "report").rglob("*.py"), *(PACKAGE / "track").rglob("*.py"),
             *(REPO_ROOT / "analysis").glob("*.py")]
    read = set().union(*(reader_names(f.read_text()) for f in files))
    assert read <= set(reader.__all__), f"read past the reader's __all__: {read - set(reader.__all__)}"
    assert set(reader.__all__) <= read, f"exported, read by no one: {set(reader.__all__) - read}"
    assert all(hasattr(reader, n) for n in reader.__all__)


def _script_lines(text: str) -> int:
    """Lines of a notebook after jupytext's YAML header (metadata a Jupyter save rewrites)."""
    lines = text.splitlines()
    if lines and lines[0] == "# ---":
        lines = lines[lines.index("# ---", 1) + 1:]
    return len(lines)


def test_notebooks_are_thin():
    assert _script_lines("# ---\n# jupyter:\n# ---\nx = 1\ny = 2\n") == 2
    long = {f.name: n for f in (REPO_ROOT / "analysis").glob("*.py")
            if (n := _script_lines(f.read_text())) > 150}
    assert not long, f"notebooks over 150 lines (logic belongs in src/): {long}"


#: notebooks that still define functions or loop over campaign data (to be moved into src/); the
#: test below fails when one of them no longer does, so the list can only shrink
NOT_YET_THIN: set[str] = set()
#: names that hold run records wherever a notebook uses them
RECORD_NAMES = {"records", "recs", "runs"}
#: the functions (the reader's, and ``claims.campaign_records``) that return campaign rows or run records
CAMPAIGN_DATA_CALLS = {"read_table", "select", "main_sweep", "main_sweep_records", "cached_records",
                       "campaign_records"}
#: builtins whose result holds what their arguments hold (sorted(rows) is rows)
PASS_THROUGH = {"sorted", "list", "tuple", "set", "dict", "reversed", "enumerate", "zip", "filter", "iter"}


def _holds_campaign_data(node: ast.AST, bound: set[str]) -> bool:
    """Whether an expression holds campaign rows or run records: it names ``RECORD_NAMES`` or a name
    in ``bound``, or calls one of ``CAMPAIGN_DATA_CALLS``, or is built from such an expression by a
    subscript, a comprehension, a ``PASS_THROUGH`` builtin or a method of it (rows.items()). A call
    of any other function does not pass the data on: its result is what src/ computed."""
    if isinstance(node, ast.Name):
        return node.id in bound or node.id in RECORD_NAMES
    if isinstance(node, ast.Call):
        f = node.func
        name = f.id if isinstance(f, ast.Name) else f.attr if isinstance(f, ast.Attribute) else None
        if name in CAMPAIGN_DATA_CALLS:
            return True
        if isinstance(f, ast.Name) and name in PASS_THROUGH:
            return any(_holds_campaign_data(a, bound) for a in node.args)
        return isinstance(f, ast.Attribute) and _holds_campaign_data(f.value, bound)
    if isinstance(node, (ast.ListComp, ast.SetComp, ast.GeneratorExp, ast.DictComp)):
        return any(_holds_campaign_data(g.iter, bound) for g in node.generators)
    return any(_holds_campaign_data(c, bound) for c in ast.iter_child_nodes(node))


def campaign_data_names(tree: ast.AST) -> set[str]:
    """The names a notebook binds (anywhere, in any order) to an expression holding campaign data."""
    assigns = [n for n in ast.walk(tree) if isinstance(n, (ast.Assign, ast.AnnAssign, ast.AugAssign, ast.NamedExpr))]
    bound: set[str] = set()
    while True:
        grown = set(bound)
        for a in assigns:
            if a.value is not None and _holds_campaign_data(a.value, bound):
                for t in (a.targets if isinstance(a, ast.Assign) else [a.target]):
                    grown |= {n.id for n in ast.walk(t) if isinstance(n, ast.Name)}
        if grown == bound:
            return bound
        bound = grown


def notebook_reductions(text: str) -> list[str]:
    """What a notebook computes that belongs in src/: function definitions, and loops or
    comprehensions (list, set, dict, generator) over campaign data (``_holds_campaign_data``:
    rows of the campaign tables, run records, and what the notebook built from them without
    calling src/). A loop over what a src/ function returned (its reduced values, e.g. to format
    them as LaTeX) is no reduction."""
    tree = ast.parse(text)
    bound = campaign_data_names(tree)
    found = []
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):  # a sort key lambda is no reduction
            found.append(f"line {node.lineno}: a function")
        iters = [node.iter] if isinstance(node, (ast.For, ast.AsyncFor)) else [g.iter for g in node.generators] \
            if isinstance(node, (ast.ListComp, ast.SetComp, ast.DictComp, ast.GeneratorExp)) else []
        found += [f"line {it.lineno}: a loop over campaign data ({ast.unparse(it)})"
                  for it in iters if _holds_campaign_data(it, bound)]
    return found


def test_the_reduction_finder_sees_functions_and_loops_over_records():
    assert notebook_reductions("x = [r for r in table]\nfor a in b:\n    pass\n") == []
    assert len(notebook_reductions("def f():\n    pass\n")) == 1
    assert len(notebook_reductions("y = [r['x'] for r in claims.campaign_records()]\n")) == 1
    assert len(notebook_reductions("for r in records:\n    pass\n")) == 1


#: a notebook that reduces the campaign's rows itself: each marked line must be found
REDUCING_NOTEBOOK = """\
from microrheology.campaign import reader as campaign_data
rows = campaign_data.read_table(FRICTION) if FRICTION.exists() else []
ratio = {(r["force"], r["particles"]): r["temperature"] - 1 for r in rows}  # found
dilute = [v for k, v in ratio.items() if k[0] <= 0.2]  # found: built from the rows
best = max(r["friction"] for r in sorted(rows, key=len))  # found
sel = campaign_data.select(rows, restitution=0.9)
F = np.array([r["force"] for r in sel])  # found
for r in campaign_data.main_sweep(rows, 0.9):  # found
    pass
"""
#: the same notebook with the reductions in src/: loops over PHIS, over what src/ returned, and
#: comprehensions that format src/'s results, none of which is a reduction
THIN_NOTEBOOK = """\
from microrheology.campaign import reader as campaign_data
rows = campaign_data.read_table(FRICTION) if FRICTION.exists() else []
check = lf.heating_check(rows)
plan = lf.host_size_plan(lf.heated_rows(rows, packing_fractions=PHIS), claims.campaign_records())
lines = [f"{p['force']:g} & {p['size']:.3g}" for p in plan]
table = {phi: lf.limit_table(rows, 0.9, packing_fraction=phi) for phi in PHIS}
text = ", ".join(f"{v:.2f}" for v in check.ratios.values())
"""


def test_the_reduction_finder_tells_a_reducing_notebook_from_a_thin_one():
    """A loop is a reduction when what it runs over came from the campaign without passing through a
    src/ function; a loop over a src/ function's result (formatting reduced values) is not."""
    found = notebook_reductions(REDUCING_NOTEBOOK)
    marked = [i for i, line in enumerate(REDUCING_NOTEBOOK.splitlines(), 1) if "# found" in line]
    assert sorted({int(f.split(":")[0].split()[1]) for f in found}) == marked, found
    assert campaign_data_names(ast.parse(REDUCING_NOTEBOOK)) == {"rows", "ratio", "dilute", "sel"}
    assert notebook_reductions(THIN_NOTEBOOK) == []


def test_notebooks_define_no_function_and_loop_over_no_campaign_data():
    found = {f.name: r for f in sorted((REPO_ROOT / "analysis").glob("*.py"))
             if (r := notebook_reductions(f.read_text()))}
    assert not {k: v for k, v in found.items() if k not in NOT_YET_THIN}, "reductions belong in src/ with a test"
    assert set(found) >= NOT_YET_THIN, f"no longer computing in the notebook: {NOT_YET_THIN - set(found)}"


#: the longest a function in src/ may be, from its ``def`` line to its last: one screen, so that a
#: longer one is split into named steps. The numba kernels are exempt (a kernel's inner loop
#: inlines by hand what a call would cost in the event loop)
MAX_FUNCTION_LINES = 60
#: decorators that make a function a numba kernel (``njit``, ``jit``, ... or anything of ``numba.``)
KERNEL_DECORATORS = {"njit", "jit", "generated_jit", "vectorize", "guvectorize", "cfunc", "stencil"}


def _is_kernel(node: ast.FunctionDef | ast.AsyncFunctionDef) -> bool:
    for d in node.decorator_list:
        f = d.func if isinstance(d, ast.Call) else d
        if isinstance(f, ast.Name) and f.id in KERNEL_DECORATORS:
            return True
        if isinstance(f, ast.Attribute) and (f.attr in KERNEL_DECORATORS or ast.unparse(f).startswith("numba.")):
            return True
    return False


def long_functions(source: str, limit: int = MAX_FUNCTION_LINES) -> dict[str, int]:
    """name -> lines of every function or method (nested ones too) over ``limit`` lines, from its
    ``def`` line to its last, that is not a numba kernel (``_is_kernel``)."""
    return {n.name: n.end_lineno - n.lineno + 1 for n in ast.walk(ast.parse(source))
            if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef)) and not _is_kernel(n)
            and n.end_lineno - n.lineno + 1 > limit}


def _function(name: str, lines: int, decorator: str = "", indent: str = "") -> str:
    """Source of a function ``lines`` long (the def line included)."""
    body = "".join(f"{indent}    x{i} = {i}\n" for i in range(lines - 1))
    return (f"{indent}@{decorator}\n" if decorator else "") + f"{indent}def {name}():\n" + body


def test_the_length_finder_sees_long_functions_and_methods_but_not_kernels():
    source = (_function("plain", 61) + _function("short", 60) + _function("kernel", 90, "njit(cache=True)")
              + _function("bare_kernel", 90, "njit") + _function("dotted", 90, "numba.jit(nopython=True)")
              + _function("cached", 90, "functools.lru_cache") + "class A:\n" + _function("method", 70, indent="    "))
    assert long_functions(source) == {"plain": 61, "cached": 90, "method": 70}
    outer = "def outer():\n" + _function("inner", 65, indent="    ") + "    return inner\n"
    assert long_functions(outer) == {"outer": 67, "inner": 65}


def test_no_function_outside_the_numba_kernels_is_over_60_lines():
    long = {f"{f.relative_to(PACKAGE)}:{name}": n for f in sorted(PACKAGE.rglob("*.py"))
            for name, n in long_functions(f.read_text()).items()}
    assert not long, f"functions over {MAX_FUNCTION_LINES} lines (split them into named steps): {long}"
    seen = {name for f in PACKAGE.rglob("*.py") for name in long_functions(f.read_text(), limit=0)}
    assert {"simulate", "direction_pairs"} <= seen  # the walk reads the package's functions
