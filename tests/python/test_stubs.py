"""The type stubs (python/m3po/*.pyi) describe the module as built.

Every public name of each submodule is in its stub and vice versa, and every function's
and method's parameters (names, kinds, defaults) equal the signature pybind11 records.
"""

import ast
import importlib
import pathlib

import pytest

import m3po

SUBMODULES = ["bounds", "verify", "estimators", "envs"]


def stub(name):
    path = pathlib.Path(m3po.__file__).with_name(f"{name}.pyi")
    return ast.parse(path.read_text())


def public(names):
    return {n for n in names if not n.startswith("_")}


def parameters(function):
    """(kind, name, default) of each parameter of an ast function, without self."""
    args = function.args
    positional = args.posonlyargs + args.args
    defaults = [None] * (len(positional) - len(args.defaults)) + args.defaults
    out = [("positional", a.arg, d) for a, d in zip(positional, defaults)]
    out += [("keyword", a.arg, d) for a, d in zip(args.kwonlyargs, args.kw_defaults)]
    return [(kind, name, None if d is None else ast.unparse(d)) for kind, name, d in out if name != "self"]


def runtime_parameters(obj):
    """The same from the signature line pybind11 puts first in the docstring."""
    line = obj.__doc__.splitlines()[0]
    head = line[:line.rindex(" -> ")] if " -> " in line else line
    return parameters(ast.parse(f"def {head}: pass").body[0])


def stub_members(node):
    """Functions, classes and annotated names of a module or class body."""
    members = {}
    for item in node.body:
        if isinstance(item, (ast.FunctionDef, ast.ClassDef)):
            members[item.name] = item
        elif isinstance(item, ast.AnnAssign):
            members[item.target.id] = item
    return members


@pytest.mark.parametrize("name", SUBMODULES)
def test_every_public_name_is_in_the_stub(name):
    module = importlib.import_module(f"m3po.{name}")
    members = stub_members(stub(name))
    assert public(members) == public(dir(module))
    for member, node in members.items():
        if isinstance(node, ast.FunctionDef):
            assert parameters(node) == runtime_parameters(getattr(module, member)), member
            assert getattr(module, member).__doc__.count("\n") > 2, f"{member} needs a docstring"


@pytest.mark.parametrize("name", SUBMODULES)
def test_every_class_member_is_in_the_stub(name):
    module = importlib.import_module(f"m3po.{name}")
    for node in stub(name).body:
        if not isinstance(node, ast.ClassDef):
            continue
        cls = getattr(module, node.name)
        assert cls.__doc__, node.name
        members = stub_members(node)
        assert public(members) == public(vars(cls)), node.name
        for member, item in members.items():
            if isinstance(item, ast.FunctionDef) and not item.decorator_list:
                assert parameters(item) == runtime_parameters(getattr(cls, member)), f"{node.name}.{member}"
        if "__init__" in members:
            assert parameters(members["__init__"]) == runtime_parameters(cls.__init__), node.name


def test_the_package_stub_names_the_submodules():
    assert public(stub_members(stub("__init__"))) | set(SUBMODULES) == public(m3po.__all__)
