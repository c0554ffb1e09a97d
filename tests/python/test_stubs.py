"""The type stubs (python/carepath/*.pyi) describe the module as built: every public class, function, method and
property is in both, with the same parameter names; and everything public has a docstring."""

import ast
import inspect
import pathlib
import re

import pytest

import carepath

STUBS = pathlib.Path(carepath.__file__).parent


def stub_of(module):
    tree = ast.parse((STUBS / f"{module}.pyi").read_text())
    out = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            members = {}
            for item in node.body:
                if isinstance(item, ast.FunctionDef):
                    members[item.name] = [a.arg for a in item.args.args + item.args.kwonlyargs if a.arg != "self"]
                elif isinstance(item, ast.AnnAssign):
                    members[item.target.id] = None
            out[node.name] = members
        elif isinstance(node, ast.FunctionDef):
            out[node.name] = [a.arg for a in node.args.args + node.args.kwonlyargs]
    return out


def runtime_parameters(function):
    """The parameter names of a pybind11 function, from the signature line(s) of its docstring."""
    names = []
    for line in (function.__doc__ or "").splitlines():
        m = re.match(r"^(?:\d+\. )?\w+\((.*)\) ->", line)
        if m:
            depth, current, args = 0, "", []
            for ch in m.group(1):
                if ch in "([":
                    depth += 1
                elif ch in ")]":
                    depth -= 1
                if ch == "," and depth == 0:
                    args.append(current)
                    current = ""
                else:
                    current += ch
            args.append(current)
            names = [a.split(":")[0].strip().lstrip("*") for a in args if a.strip() and a.strip() != "*"]
            break
    return [n for n in names if n != "self"]


@pytest.mark.parametrize("module", ["core", "planner", "mdp"])
def test_the_stubs_match_the_module(module):
    mod = getattr(carepath, module)
    stub = stub_of(module)
    public = {n: o for n, o in vars(mod).items() if not n.startswith("_") and not inspect.ismodule(o)}
    assert set(public) == set(stub), f"only in the module: {set(public) - set(stub)}; only in the stub: {set(stub) - set(public)}"
    for name, obj in public.items():
        if inspect.isclass(obj):
            if issubclass(obj, BaseException):
                continue
            members = {n: getattr(obj, n) for n in vars(obj) if not n.startswith("_")}
            declared = {n for n in stub[name] if not n.startswith("_")}
            assert set(members) == declared, (
                f"{module}.{name}: only in the module {set(members) - declared}, "
                f"only in the stub {declared - set(members)}")
            for n, m in members.items():
                if callable(m) and not isinstance(m, (property, tuple)) and stub[name][n] is not None:
                    assert runtime_parameters(m) == stub[name][n], f"{module}.{name}.{n}"
            if "__init__" in stub[name]:
                assert runtime_parameters(obj.__init__) == stub[name]["__init__"], f"{module}.{name}.__init__"
        else:
            assert runtime_parameters(obj) == stub[name], f"{module}.{name}"


def test_everything_public_has_a_docstring():
    missing = []
    for module in ("core", "planner", "mdp"):
        mod = getattr(carepath, module)
        assert (mod.__doc__ or "").strip()
        for name, obj in vars(mod).items():
            if name.startswith("_") or inspect.ismodule(obj):
                continue
            if inspect.isclass(obj):
                if not (obj.__doc__ or "").strip():
                    missing.append(f"{module}.{name}")
                for member_name in vars(obj):
                    member = getattr(obj, member_name)
                    if member_name.startswith("_") or isinstance(member, tuple):
                        continue
                    doc = [line for line in (getattr(member, "__doc__", None) or "").splitlines() if line.strip()]
                    # A pybind11 method's first line is its signature: prose must follow it.
                    if len(doc) < (1 if isinstance(member, property) else 2):
                        missing.append(f"{module}.{name}.{member_name}")
            elif len([line for line in (obj.__doc__ or "").splitlines() if line.strip()]) < 2:
                missing.append(f"{module}.{name}()")
    assert not missing
