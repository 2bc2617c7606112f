"""Every name and member of Blender 5.0's Freestyle API exists in linework.freestyle.

``data/freestyle_api.json`` lists, module by module, every public name of Blender 5.0.1's
``freestyle`` package (read by introspection of ``bpy``): its kind, and for classes their bases
and the members they add.
"""

import importlib
import inspect
import json
from pathlib import Path

import pytest

API = json.loads((Path(__file__).parent / "data" / "freestyle_api.json").read_text())
CASES = [(module, name, spec) for module, names in API.items() for name, spec in names.items()]


def kind_of(obj):
    if inspect.isclass(obj):
        return "class"
    if inspect.ismodule(obj) or type(obj).__name__ == "SimpleNamespace":
        return "module"
    if callable(obj):
        return "function"
    return "value"


@pytest.mark.parametrize("module,name,spec", CASES, ids=[f"{m}.{n}" for m, n, _ in CASES])
def test_name_exists_with_its_kind_and_members(module, name, spec):
    mod = importlib.import_module(f"linework.freestyle.{module}")
    assert hasattr(mod, name), f"freestyle.{module} lacks {name}"
    obj = getattr(mod, name)
    expected = spec.get("kind")
    if expected in ("class", "function", "module"):
        assert kind_of(obj) == expected, f"{name} is a {kind_of(obj)}, Blender's is a {expected}"
    if expected == "class":
        missing = [m for m in spec.get("own_members", []) if not hasattr(obj, m)]
        assert not missing, f"{module}.{name} lacks {missing}"
        for base in spec.get("bases", []):
            names = {b.__name__ for b in inspect.getmro(obj)}
            assert base in names or base in ("int", "tuple"), f"{name} is not a {base}"
