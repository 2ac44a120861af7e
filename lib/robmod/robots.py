"""The robot catalogue: one TOML file per robot in ``data/robots`` (book 2.9 and the slides).

>>> from robmod import robots
>>> arm = robots.load("three_link_planar", a3=0.3)   # any named parameter overridden
>>> arm.n, arm.spec["parameters"]["a3"]
(3, 0.3)

A file holds ``title``, ``source``, ``[parameters]`` (default value of every named length),
``[[links]]`` rows with ``joint`` ('R' or 'P'), ``a``, ``alpha``, ``d`` and optional ``theta`` (the
joint offset) and ``qlim``, and optional ``[base]`` / ``[tool]`` tables with ``R`` and ``p``. Entries are
numbers, parameter names or expressions such as ``"pi/2"`` or ``"-a2"``.
"""

import ast
import math
import operator
import tomllib
from pathlib import Path

import numpy as np

from ._checks import fields
from .arm import JOINT_TYPES, Link, SerialArm

DATA_DIR = Path(__file__).resolve().parents[2] / "data" / "robots"

_TOP_KEYS = {"title", "source", "notes", "first_joint", "parameters", "links", "base", "tool", "task", "singularities",
             "dynamics"}
_LINK_KEYS = {"joint", "a", "alpha", "d", "theta", "qlim"}
_FUNCTIONS = ("sin", "cos", "sqrt")
_OPS = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul, ast.Div: operator.truediv,
        ast.Pow: operator.pow, ast.USub: operator.neg, ast.UAdd: operator.pos}


def evaluate(expr, names):
    """Value of a table entry: a number, or an arithmetic expression (+ − * / **) over ``names``.

    ``names`` maps parameter names (and ``pi``) to numbers or to sympy symbols, so the same table gives the
    numeric arm and the symbolic one; where ``names`` also holds ``sin``, ``cos`` or ``sqrt``, those may be
    called. Anything else (other calls, attributes) is refused with a ValueError.
    """
    if isinstance(expr, bool) or not isinstance(expr, (int, float, str)):
        raise ValueError(f"expected a number or an expression string; got {expr!r}")
    if not isinstance(expr, str):
        return expr

    def walk(node):
        if isinstance(node, ast.Expression):
            return walk(node.body)
        if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)):
            return node.value
        if isinstance(node, ast.Name):
            if node.id not in names:
                known = ", ".join(sorted(names))
                raise ValueError(f"unknown name {node.id!r} in {expr!r}; known names: {known}")
            return names[node.id]
        if isinstance(node, ast.BinOp) and type(node.op) in _OPS:
            return _OPS[type(node.op)](walk(node.left), walk(node.right))
        if isinstance(node, ast.UnaryOp) and type(node.op) in _OPS:
            return _OPS[type(node.op)](walk(node.operand))
        if (isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id in _FUNCTIONS
                and node.func.id in names and len(node.args) == 1 and not node.keywords):
            return names[node.func.id](walk(node.args[0]))
        raise ValueError(f"{expr!r} is not a plain arithmetic expression of numbers and parameter names")

    try:
        tree = ast.parse(expr, mode="eval")
    except SyntaxError as exc:
        raise ValueError(f"{expr!r} is not a valid expression ({exc.msg})") from None
    return walk(tree)


def names():
    """Names of every robot in the catalogue (the files in ``data/robots``), sorted."""
    return sorted(path.stem for path in DATA_DIR.glob("*.toml"))


def path_of(name):
    """Path of the robot file for ``name`` (a catalogue name, or a path to a ``.toml`` file)."""
    candidate = Path(name)
    if candidate.suffix == ".toml":
        if not candidate.is_file():
            raise ValueError(f"robot file {candidate} does not exist")
        return candidate
    path = DATA_DIR / f"{name}.toml"
    if not path.is_file():
        raise ValueError(f"unknown robot {name!r}; the catalogue has: {', '.join(names())}")
    return path


def read(name):
    """The parsed robot file (a dict), checked for its top-level structure; errors name the file."""
    path = path_of(name)
    try:
        spec = tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"{path.name}: not valid TOML ({exc})") from None
    fields(spec, _TOP_KEYS, ("title", "source", "links"), path.name)
    if not isinstance(spec["links"], list) or not spec["links"]:
        raise ValueError(f"{path.name}: 'links' must be a non-empty array of tables ([[links]])")
    spec["file"], spec["path"] = path.name, str(path)
    spec.setdefault("parameters", {})
    return spec


def parameters(spec, overrides):
    """The file's default parameters updated with ``overrides``; unknown or non-numeric ones are errors."""
    values = dict(spec["parameters"])
    for key, value in values.items():
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ValueError(f"{spec['file']}: parameter {key!r} must be a number; got {value!r}")
    unknown = set(overrides) - set(values)
    if unknown:
        listed = ", ".join(sorted(values)) or "none"
        raise ValueError(f"{spec['name']} has no parameter(s) {sorted(unknown)}; its parameters: {listed}")
    for key, value in overrides.items():
        if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
            raise ValueError(f"parameter {key!r} must be a number; got {value!r}")
        values[key] = float(value)
    return values


def link_rows(spec):
    """The ``[[links]]`` rows checked field by field; each error names the file, the link and the field."""
    rows = []
    for i, row in enumerate(spec["links"], start=1):
        where = f"{spec['file']}: link {i}"
        if not isinstance(row, dict):
            raise ValueError(f"{where}: must be a table with fields joint, a, alpha, d")
        fields(row, _LINK_KEYS, ("joint", "a", "alpha", "d"), where)
        if row["joint"] not in JOINT_TYPES:
            raise ValueError(f"{where}: field 'joint' must be 'R' or 'P'; got {row['joint']!r}")
        rows.append(row)
    return rows


def _number(value, names, where):
    try:
        result = float(evaluate(value, names))
    except (ValueError, TypeError, ZeroDivisionError) as exc:
        raise ValueError(f"{where}: {exc}") from None
    if not math.isfinite(result):
        raise ValueError(f"{where}: must be finite; got {result}")
    return result


def _transform(table, names, where):
    """A base/tool table {R = 3×3, p = 3} of numbers or expressions as a 4×4 array."""
    unknown = set(table) - {"R", "p"}
    if unknown:
        raise ValueError(f"{where}: unknown field(s) {sorted(unknown)}; allowed: ['R', 'p']")
    R = table.get("R", np.eye(3).tolist())
    p = table.get("p", [0, 0, 0])
    if np.shape(R) != (3, 3) or np.shape(p) != (3,):
        raise ValueError(f"{where}: R must be 3×3 and p of length 3; got shapes {np.shape(R)}, {np.shape(p)}")
    A = np.eye(4)
    A[:3, :3] = [[_number(x, names, f"{where}.R") for x in row] for row in R]
    A[:3, 3] = [_number(x, names, f"{where}.p") for x in p]
    return A


def _check_singularities(spec, names, n):
    """The ``task`` name and the ``[singularities]`` expressions (functions of q1 … qn) must evaluate."""
    if "task" in spec and not isinstance(spec["task"], str):
        raise ValueError(f"{spec['file']}: field 'task' must be the name of a task space; got {spec['task']!r}")
    table = spec.get("singularities", {})
    if not isinstance(table, dict):
        raise ValueError(f"{spec['file']}: 'singularities' must be a table of kind = \"expression\"")
    first = spec.get("first_joint", 1)
    trial = {**names, "sin": math.sin, "cos": math.cos, "sqrt": math.sqrt,
             **{f"q{i + first}": 0.1 * (i + 1) for i in range(n)}}
    for kind, expr in table.items():
        _number(expr, trial, f"{spec['file']}: singularities.{kind}")


def load(name, **params):
    """A :class:`~robmod.arm.SerialArm` from ``data/robots/NAME.toml`` (or a path), parameters overridden.

    >>> load("anthropomorphic").joint_types
    'RRR'
    """
    spec = read(name)
    spec["name"] = Path(name).stem
    spec["parameters"] = parameters(spec, params)
    names_ = {"pi": math.pi, **spec["parameters"]}
    links = []
    for i, row in enumerate(link_rows(spec), start=1):
        where = f"{spec['file']}: link {i}"
        fields = {f: _number(row.get(f, 0), names_, f"{where}, field {f!r}") for f in ("a", "alpha", "d", "theta")}
        qlim = row.get("qlim")
        if qlim is not None:
            if not isinstance(qlim, list) or len(qlim) != 2:
                raise ValueError(f"{where}, field 'qlim': must be [lower, upper]; got {qlim!r}")
            qlim = tuple(_number(v, names_, f"{where}, field 'qlim'") for v in qlim)
        try:
            links.append(Link(joint=row["joint"], qlim=qlim, **fields))
        except ValueError as exc:
            raise ValueError(f"{where}: {exc}") from None
    _check_singularities(spec, names_, len(links))
    base = _transform(spec["base"], names_, f"{spec['file']}: base") if "base" in spec else None
    tool = _transform(spec["tool"], names_, f"{spec['file']}: tool") if "tool" in spec else None
    try:
        return SerialArm(links, base=base, tool=tool, name=spec["name"], title=spec["title"],
                         source=spec["source"], first_joint=spec.get("first_joint", 1), spec=spec)
    except ValueError as exc:
        raise ValueError(f"{spec['file']}: {exc}") from None
