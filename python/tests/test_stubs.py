"""The type stubs (vantage/_vantage.pyi) match the compiled module: the same public names, and for
every function and method the same parameters, in the same order and kind, with the same defaults."""

import ast
import inspect
import pathlib
import re

import pytest

import vantage
from vantage import _vantage


def stub_tree():
    return ast.parse(pathlib.Path(_vantage.__file__).with_name("_vantage.pyi").read_text())


def stub_params(fn: ast.FunctionDef):
    """[(name, kind, default)], kind 'p' (positional or keyword) or 'k' (keyword only)."""
    a = fn.args
    positional = a.args
    defaults = [None] * (len(positional) - len(a.defaults)) + list(a.defaults)
    out = [(p.arg, "p", ast.literal_eval(d) if d is not None else inspect.Parameter.empty)
           for p, d in zip(positional, defaults)]
    for p, d in zip(a.kwonlyargs, a.kw_defaults):
        out.append((p.arg, "k", ast.literal_eval(d) if d is not None else inspect.Parameter.empty))
    if a.kwarg:
        out.append((a.kwarg.arg, "**", inspect.Parameter.empty))
    return [p for p in out if p[0] != "self"]


def module_params(obj):
    """The same, from pybind11's signature line in the docstring."""
    line = obj.__doc__.splitlines()[0]
    inner = line[line.index("(") + 1 : line.rindex(") ->")]
    parts, depth, cur = [], 0, ""
    for ch in inner:  # split on the commas outside brackets
        if ch in "[(":
            depth += 1
        elif ch in "])":
            depth -= 1
        if ch == "," and depth == 0:
            parts.append(cur.strip())
            cur = ""
        else:
            cur += ch
    if cur.strip():
        parts.append(cur.strip())
    out, kind = [], "p"
    for part in parts:
        if part == "*":
            kind = "k"
            continue
        if part.startswith("**"):
            out.append((re.match(r"\*\*(\w+)", part).group(1), "**", inspect.Parameter.empty))
            continue
        name = re.match(r"\w+", part).group(0)
        default = inspect.Parameter.empty
        if " = " in part:
            text = part.split(" = ", 1)[1]
            default = ast.literal_eval(text)
        out.append((name, kind, default))
    return [p for p in out if p[0] != "self"]


def normalise(params):
    return [(n, k, tuple(d) if isinstance(d, list) else d) for n, k, d in params]


@pytest.mark.unit
def test_the_stubs_match_the_module():
    tree = stub_tree()
    public = {n for n in dir(_vantage) if not n.startswith("_")} | {"__version__"}
    stubbed = set()
    checked = 0
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            stubbed.add(node.name)
            assert normalise(stub_params(node)) == normalise(module_params(getattr(_vantage, node.name))), node.name
            checked += 1
        elif isinstance(node, ast.ClassDef):
            stubbed.add(node.name)
            cls = getattr(_vantage, node.name)
            members = {n for n in dir(cls) if not n.startswith("_")}
            seen = set()
            for item in node.body:
                if not isinstance(item, ast.FunctionDef):
                    continue
                seen.add(item.name)
                decorators = {ast.unparse(d) for d in item.decorator_list}
                attr = inspect.getattr_static(cls, item.name)
                if "property" in decorators or any(d.endswith(".setter") for d in decorators):
                    assert isinstance(attr, property), f"{node.name}.{item.name} is not a property"
                    continue
                assert normalise(stub_params(item)) == normalise(module_params(getattr(cls, item.name))), \
                    f"{node.name}.{item.name}"
                checked += 1
            assert members == seen - {"__init__"}, (node.name, members ^ (seen - {"__init__"}))
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            stubbed.add(node.target.id)
    assert public <= stubbed, public - stubbed
    assert checked >= 12
    assert set(vantage.__all__) <= public
