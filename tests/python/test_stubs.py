# The type stubs (src/python/rct/__init__.pyi) against the module itself: every public function
# and class of rct is in the stubs and every stubbed one exists, each function with the same
# parameters (names, kinds, which have defaults), each class with the same public members.
import ast
import inspect
import os

import rct


def _stubs(source_dir):
    path = os.path.join(source_dir, "src", "python", "rct", "__init__.pyi")
    with open(path) as f:
        return ast.parse(f.read())


def _public(names):
    return {n for n in names if not n.startswith("_")}


def _stub_parameters(fn: ast.FunctionDef):
    a = fn.args
    out = []
    positional = a.posonlyargs + a.args
    first_default = len(positional) - len(a.defaults)
    for i, p in enumerate(positional):
        out.append((p.arg, "positional", i >= first_default))
    if a.vararg:
        out.append((a.vararg.arg, "var_positional", False))
    for p, d in zip(a.kwonlyargs, a.kw_defaults):
        out.append((p.arg, "keyword_only", d is not None))
    if a.kwarg:
        out.append((a.kwarg.arg, "var_keyword", False))
    return out


def _parameters(f):
    kinds = {inspect.Parameter.POSITIONAL_ONLY: "positional",
             inspect.Parameter.POSITIONAL_OR_KEYWORD: "positional",
             inspect.Parameter.VAR_POSITIONAL: "var_positional",
             inspect.Parameter.KEYWORD_ONLY: "keyword_only",
             inspect.Parameter.VAR_KEYWORD: "var_keyword"}
    return [(p.name, kinds[p.kind], p.default is not inspect.Parameter.empty)
            for p in inspect.signature(f).parameters.values()]


def test_the_stubs_declare_exactly_the_modules_functions_with_their_parameters(source_dir):
    tree = _stubs(source_dir)
    stubbed = {n.name: n for n in tree.body if isinstance(n, ast.FunctionDef)}
    module = {n for n, v in vars(rct).items()
              if inspect.isfunction(v) and v.__module__ == "rct"}
    assert _public(stubbed) == _public(module)
    for name in _public(module):
        assert _stub_parameters(stubbed[name]) == _parameters(getattr(rct, name)), name


def test_the_stubs_declare_the_modules_classes_and_their_public_members(source_dir):
    tree = _stubs(source_dir)
    stubbed = {n.name: n for n in tree.body if isinstance(n, ast.ClassDef)}
    module = {n for n, v in vars(rct).items() if inspect.isclass(v)
              and (v.__module__ == "rct" or v.__module__.startswith("rct."))}
    assert _public(stubbed) == _public(module)
    for name in sorted(_public(module)):
        members = set()
        for node in stubbed[name].body:
            if isinstance(node, ast.FunctionDef):
                members.add(node.name)
            elif isinstance(node, ast.AnnAssign):
                members.add(node.target.id)
        cls = getattr(rct, name)
        own = {m for m in vars(cls) if not m.startswith("_")}
        fields = set(getattr(cls, "__dataclass_fields__", {}))
        slots = set(getattr(cls, "__slots__", ()))
        assert _public(own | fields | slots) <= members | {"__init__"}, name
        missing = {m for m in members if not hasattr(cls, m) and m not in fields | slots}
        assert not missing, (name, missing)
