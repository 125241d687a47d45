"""The package layout is the architecture, and docs/architecture.md names real code."""

from __future__ import annotations

import ast
import functools
import importlib
import inspect
import pkgutil
import re
from pathlib import Path

import resolver_circuits

ROOT = Path(__file__).resolve().parent.parent
STAGES = {
    "core",
    "circuit",
    "parts",
    "spice",
    "validation",
    "hardware",
    "dynamics",
    "codegen",
    "commands",
}


def _modules() -> list[str]:
    return [
        m.name
        for m in pkgutil.walk_packages(resolver_circuits.__path__, "resolver_circuits.")
        if not m.name.endswith("__main__")
    ]


def test_top_level_lists_stage_folders_and_a_handful_of_modules() -> None:
    found = {m.name: m.ispkg for m in pkgutil.iter_modules(resolver_circuits.__path__)}
    assert {name for name, is_package in found.items() if is_package} == STAGES
    modules = {name for name, is_package in found.items() if not is_package} - {"__main__"}
    assert len(modules) <= 8, sorted(modules)


def test_architecture_page_names_real_modules_and_types() -> None:
    text = (ROOT / "docs" / "architecture.md").read_text(encoding="utf-8")
    stage = r"(?:core|circuit|parts|spice|validation|hardware|dynamics|commands)"
    names = set(re.findall(rf"[`\"]({stage}(?:\.[A-Za-z_]+)+)", text))
    files = {"json", "md", "cir", "py", "toml", "svg", "csv", "xml"}
    names = {n for n in names if n.rsplit(".", 1)[-1] not in files}
    assert len(names) > 15
    for dotted in sorted(names):
        parts = dotted.split(".")
        for split in range(len(parts), 0, -1):
            try:
                target: object = importlib.import_module(
                    "resolver_circuits." + ".".join(parts[:split])
                )
            except ModuleNotFoundError:
                continue
            for attribute in parts[split:]:
                assert hasattr(target, attribute), f"docs/architecture.md: {dotted} does not exist"
                target = getattr(target, attribute)
            break
        else:
            raise AssertionError(f"docs/architecture.md: {dotted} is no module of the package")


def test_no_public_function_returns_an_untyped_dict() -> None:
    """Stages pass frozen dataclasses, not ``dict[str, Any]``; the JSON documents of the
    edges are built inside their typed classes (``Interface.document`` is the one exception:
    it is ``interface.json`` itself)."""
    allowed = {"resolver_circuits.circuit.interface.Interface.document"}
    offenders = []
    for name in _modules():
        module = importlib.import_module(name)
        for attr, value in vars(module).items():
            if attr.startswith("_") or getattr(value, "__module__", None) != name:
                continue
            members = [(attr, value)]
            if inspect.isclass(value):
                members = [
                    (f"{attr}.{k}", v)
                    for k, v in vars(value).items()
                    if not k.startswith("_") and callable(v)
                ]
            for qualified, function in members:
                annotation = getattr(function, "__annotations__", {}).get("return", "")
                if "dict[str, Any]" in str(annotation) and f"{name}.{qualified}" not in allowed:
                    offenders.append(f"{name}.{qualified}")
    assert offenders == []


LEAVES = {"errors", "jsontext", "figures"}


@functools.cache
def _trees() -> tuple[tuple[Path, ast.Module], ...]:
    """Every package module, parsed once for all the tests here."""
    paths = sorted((ROOT / "resolver_circuits").rglob("*.py"))
    return tuple((p, ast.parse(p.read_text(encoding="utf-8"))) for p in paths)


@functools.cache
def _walk(path: Path) -> tuple[ast.AST, ...]:
    """Every node of a module's tree (``ast.walk``), listed once for all the tests here."""
    return tuple(ast.walk(dict(_trees())[path]))


def _package_imports() -> dict[str, set[str]]:
    """Top-level unit (package or module) -> the units it imports, from the code's own
    import statements (``ast``), lazy imports included."""
    root = ROOT / "resolver_circuits"
    edges: dict[str, set[str]] = {}
    for path, _ in _trees():
        parts = path.relative_to(root).parts
        source = parts[0] if len(parts) > 1 else parts[0].removesuffix(".py")
        for node in _walk(path):
            names: list[str] = []
            if isinstance(node, ast.ImportFrom) and node.module:
                names = [node.module]
            elif isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            for name in names:
                dotted = name.split(".")
                if dotted[0] == "resolver_circuits" and len(dotted) > 1 and dotted[1] != source:
                    edges.setdefault(source, set()).add(dotted[1])
    return edges


def test_packages_form_an_acyclic_import_graph_drawn_in_the_docs() -> None:
    edges = _package_imports()
    stages = {s: {d for d in edges.get(s, set()) if d in STAGES | {"spec"}} for s in STAGES}
    stages["spec"] = {d for d in edges.get("spec", set()) if d in STAGES}
    order: list[str] = []
    visiting: set[str] = set()

    def visit(unit: str, path: tuple[str, ...]) -> None:
        assert unit not in visiting, f"import cycle: {' -> '.join((*path, unit))}"
        if unit in order:
            return
        visiting.add(unit)
        for target in sorted(stages.get(unit, set())):
            visit(target, (*path, unit))
        visiting.discard(unit)
        order.append(unit)

    for unit in sorted(stages):
        visit(unit, ())
    text = (ROOT / "docs" / "architecture.md").read_text(encoding="utf-8")
    block = text.split("## Packages and their imports", 1)[1].split("```mermaid", 1)[1]
    drawn = set(re.findall(r"^\s+(\w+) --> (\w+)$", block.split("```", 1)[0], re.M))
    derived = {(a, b) for a, targets in stages.items() for b in targets}
    assert drawn == derived, (sorted(derived - drawn), sorted(drawn - derived))
    assert "hardware" not in stages["validation"] and "spec" not in stages["circuit"]


def test_no_two_modules_share_a_name() -> None:
    """A name means one thing. ``commands/NAME.py`` is the subcommand NAME (it may share the
    name of the stage module it calls); ``reference.py`` is the documented path of
    ``core.reference`` itself."""
    seen: dict[str, list[str]] = {}
    for path in (ROOT / "resolver_circuits").rglob("*.py"):
        if path.name == "__init__.py" or path.parent.name == "commands":
            continue
        seen.setdefault(path.name, []).append(str(path.relative_to(ROOT)))
    shared = {n: p for n, p in seen.items() if len(p) > 1 and n != "reference.py"}
    assert shared == {}


def test_only_the_compile_chain_calls_the_lowering() -> None:
    for path, _ in _trees():
        if path.name in ("compile.py", "lower.py"):
            continue
        for node in _walk(path):
            if (
                isinstance(node, ast.ImportFrom)
                and node.module == "resolver_circuits.circuit.realisation.lower"
            ):
                imported = {a.name for a in node.names}
                assert not imported & {"lower", "design"}, f"{path} runs a part of the chain"


def test_every_json_document_goes_through_the_one_writer() -> None:
    for path, _ in _trees():
        if path.name == "jsontext.py":
            continue
        for node in _walk(path):
            if isinstance(node, ast.Attribute) and node.attr in ("dumps", "dump"):
                owner = node.value
                assert not (isinstance(owner, ast.Name) and owner.id == "json"), (
                    f"{path}: json.{node.attr} outside jsontext.json_text"
                )


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _imported_modules(node: ast.Import | ast.ImportFrom, known: set[str]) -> list[str]:
    if isinstance(node, ast.Import):
        return [a.name for a in node.names if a.name.startswith("resolver_circuits")]
    base = node.module or ""
    if not base.startswith("resolver_circuits"):
        return []
    return [f"{base}.{a.name}" if f"{base}.{a.name}" in known else base for a in node.names]


def test_package_imports_are_at_the_top_and_no_two_modules_import_each_other() -> None:
    """No import of the package inside a function or an ``if TYPE_CHECKING`` block (a lazy
    import is a cycle breaker), and the module graph of the top-level imports has no cycle."""
    known = {_module_name(p) for p, _ in _trees()}
    edges: dict[str, set[str]] = {}
    for path, tree in _trees():
        top = {id(n) for n in tree.body if isinstance(n, ast.Import | ast.ImportFrom)}
        for node in _walk(path):
            if isinstance(node, ast.Import | ast.ImportFrom) and _imported_modules(node, known):
                assert id(node) in top, f"{path}:{node.lineno}: import the package at the top"
                edges.setdefault(_module_name(path), set()).update(
                    m for m in _imported_modules(node, known) if m != _module_name(path)
                )
    state: dict[str, int] = {}  # 1 on the current path, 2 done

    def visit(module: str, path: tuple[str, ...]) -> None:
        state[module] = 1
        for target in sorted(edges.get(module, ())):
            assert state.get(target) != 1, f"import cycle: {' -> '.join((*path, target))}"
            if target not in state:
                visit(target, (*path, target))
        state[module] = 2

    for module in sorted(edges):
        if module not in state:
            visit(module, (module,))
