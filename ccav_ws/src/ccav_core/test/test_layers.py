"""The core's folders are its layers: a module imports only from its own layer and the layers
below it (imports under ``if TYPE_CHECKING:`` are for annotations only and not counted), and
nothing in the core imports rclpy or matplotlib's pyplot."""

import ast
import pathlib

CORE = pathlib.Path(__file__).resolve().parents[1] / "ccav_core"
# lowest first; a layer may import the layers before it
LAYERS = (
    "errors",
    "chunked",
    "kernels",
    "checkpoint",
    "revision",
    "model",
    "trust",
    "cells",
    "routing",
    "cctc",
    "capacity",
    "sim",
    "experiments",
    "offline",
    "precompile",
)


def _runtime_imports(tree: ast.Module) -> list[str]:
    type_checking = {
        id(n)
        for node in ast.walk(tree)
        if isinstance(node, ast.If) and getattr(node.test, "id", "") == "TYPE_CHECKING"
        for n in ast.walk(node)
    }
    names = []
    for node in ast.walk(tree):
        if id(node) in type_checking:
            continue
        if isinstance(node, ast.ImportFrom) and node.module:
            names.append(node.module)
        elif isinstance(node, ast.Import):
            names += [alias.name for alias in node.names]
    return names


def _layer(module: str) -> str:
    return module.split(".")[1].removesuffix(".py")


def test_every_module_belongs_to_a_layer():
    for path in CORE.rglob("*.py"):
        parts = path.relative_to(CORE).parts
        if parts != ("__init__.py",):
            assert parts[0].removesuffix(".py") in LAYERS, path


def test_layers_import_only_downwards():
    violations = []
    for path in CORE.rglob("*.py"):
        parts = path.relative_to(CORE).parts
        if parts == ("__init__.py",):
            continue
        own = LAYERS.index(parts[0].removesuffix(".py"))
        for module in _runtime_imports(ast.parse(path.read_text())):
            if module.startswith("ccav_core.") and LAYERS.index(_layer(module)) > own:
                violations.append(f"{path.relative_to(CORE)} imports {module}")
    assert not violations, violations


def test_the_core_imports_no_ros_and_no_pyplot():
    for path in CORE.rglob("*.py"):
        imports = _runtime_imports(ast.parse(path.read_text()))
        assert not [m for m in imports if m.split(".")[0] in {"rclpy", "rosidl_runtime_py"}], path
        assert "matplotlib.pyplot" not in imports, path
