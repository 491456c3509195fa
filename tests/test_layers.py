"""The import structure of the project's packages: solver/ (floor 1) <- analysis/ (2) <- reports/ (3) <- workflow/.

Every .py file under solver/, analysis/ and reports/ is parsed with ast, and every import in it counts, at module
level or inside a function (a lazy import hides a dependency, it does not remove it). The graph links modules of
these packages (a package is its __init__.py); `from P import N` links to the submodule P.N where there is one,
else to P itself. Importing a submodule runs its parent package's __init__ too; that implicit arrow is not drawn
(every module would then lean on its package face, and the graph would say nothing).

Checked: (a) no cycle among the project's modules; (b) arrows point only down the floors: solver imports
none of analysis, reports, workflow, and analysis imports no reports (nor workflow).
"""
import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("solver", "analysis", "reports")
FLOOR = {"solver": 1, "analysis": 2, "reports": 3, "workflow": 4}

# Known cycles not yet broken, each as its sorted list of modules, with why it is left. Empty: there are none (the
# three found when this test was written are broken: reports.tables <-> reports.captions, solver.scenes.fields <->
# decaying_box with the package face, analysis.targets <-> analysis.validation). A new entry needs a reason here and
# a plan to remove it.
KNOWN_CYCLES = []


def module_name(path):
    rel = path.relative_to(ROOT).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def project_modules():
    """{module name: (path, is_package)} of every .py file under the project packages."""
    mods = {}
    for pkg in PACKAGES:
        for path in sorted((ROOT / pkg).rglob("*.py")):
            if "__pycache__" in path.parts:
                continue
            mods[module_name(path)] = (path, path.name == "__init__.py")
    return mods


def _resolve_relative(module, is_package, level, name):
    """The absolute module of `from <level dots><name> import ...` written in `module`."""
    base = module.split(".")
    if not is_package:
        base = base[:-1]  # a plain module's dots count from its package
    if level > 1:
        base = base[: len(base) - (level - 1)]
    return ".".join(base + ([name] if name else []))


def imports_of(module, path, is_package, mods):
    """[(imported project module, line)] of every import statement in the file, nested ones included."""
    out = []
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            for alias in node.names:
                out.append((alias.name, node.lineno))
        elif isinstance(node, ast.ImportFrom):
            base = (_resolve_relative(module, is_package, node.level, node.module) if node.level
                    else node.module)
            for alias in node.names:
                sub = f"{base}.{alias.name}"
                out.append((sub if sub in mods else base, node.lineno))
    hits = []
    for target, line in out:
        top = target.split(".")[0]
        if top not in FLOOR:
            continue
        # `import a.b.c` or `from a.b.c import x` where a.b.c is not a file (an attribute): its nearest module
        while target not in mods and "." in target:
            target = target.rsplit(".", 1)[0]
        hits.append((target, line))
    return hits


def import_graph():
    """{module: {imported module: first line}} between the project's modules (self-imports dropped)."""
    mods = project_modules()
    graph = {}
    for name, (path, is_pkg) in mods.items():
        edges = {}
        for target, line in imports_of(name, path, is_pkg, mods):
            if target != name:
                edges.setdefault(target, line)
        graph[name] = edges
    return graph


def cycles(graph):
    """The strongly connected components of more than one module (Tarjan), each sorted."""
    index, low, stack, on, out = {}, {}, [], set(), []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph.get(v, ()):
            if w not in graph:
                continue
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
    return sorted(out)


def _describe(comp, graph):
    inside = set(comp)
    return "\n".join(f"    {a} -> {b} (line {graph[a][b]})" for a in comp for b in sorted(graph[a]) if b in inside)


def test_the_graph_sees_lazy_and_relative_imports():
    """The graph is not empty-handed: a top-level, a relative and a function-level import are all arrows."""
    g = import_graph()
    assert "reports.format" in g["reports.tables"]  # from .format import ... (module level, relative)
    assert "solver.output" in g["solver.scenes.fields"]  # from ..output import ... inside provenance(): lazy
    assert "solver.scenes.random_field" in g["solver.scenes.decaying_box"]
    assert "solver.scenes.fields" in g["solver.scenes.decaying_box"]  # from . import fields: the submodule
    assert "solver.version" in g["solver"] and "solver.version" in g["solver.scenes.fields"]
    assert "analysis.targets" in g["reports.tables"]  # absolute


def test_no_import_cycles():
    g = import_graph()
    found = [c for c in cycles(g) if c not in KNOWN_CYCLES]
    assert not found, "import cycles:\n" + "\n\n".join(_describe(c, g) for c in found)


def test_known_cycles_are_still_cycles():
    """An exception that no longer exists is removed from KNOWN_CYCLES."""
    assert all(c in cycles(import_graph()) for c in KNOWN_CYCLES)


def test_arrows_point_down():
    g = import_graph()
    up = [f"{a} -> {b} (line {line})" for a, edges in g.items() for b, line in edges.items()
          if FLOOR[b.split(".")[0]] > FLOOR[a.split(".")[0]]]
    assert not up, "imports from a lower floor of a higher one:\n  " + "\n  ".join(up)


def test_tables_and_format_do_not_import_captions():
    """The two low-level report modules that captions build on never reach back up to the captions."""
    g = import_graph()
    for low in ("reports.tables", "reports.format"):
        assert not [m for m in g[low] if m == "reports.captions" or m.startswith("reports.captions.")], low
