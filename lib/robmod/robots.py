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
import importlib.resources
import math
import operator
import os
import re
import tomllib
from pathlib import Path

import numpy as np

from ._checks import fields
from .arm import JOINT_TYPES, Link, SerialArm

# The robot files ship inside the package as robmod.robot_files (pyproject.toml maps data/robots there), so an
# editable install, a wheel and repo2docker's plain `pip install .` all carry the whole catalogue.
DATA_DIR = importlib.resources.files("robmod.robot_files")

_TOP_KEYS = {"title", "source", "notes", "first_joint", "parameters", "links", "base", "tool", "task", "singularities",
             "dynamics"}
_LINK_KEYS = {"joint", "a", "alpha", "d", "theta", "qlim"}
_FUNCTIONS = ("sin", "cos", "sqrt")
_OPS = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul, ast.Div: operator.truediv,
        ast.Pow: operator.pow, ast.USub: operator.neg, ast.UAdd: operator.pos}
#: Bounds of the expression evaluator, so that no robot file can make it hang or overflow (``9**9**9``).
MAX_EXPRESSION_LENGTH = 200  # characters of one expression
MAX_DEPTH = 32  # nesting of its operations (a sum of k terms nests k deep)
MAX_EXPONENT = 64  # |n| in x**n
MAX_FILE_BYTES = 1_000_000  # size of one robot file
_EXACT = 2**53  # an integer beyond this is carried as a float, so that float overflow bounds it


def _bounded(value, expr):
    """A numeric intermediate result kept in range: a big int becomes a float; inf, nan and complex are refused."""
    if isinstance(value, complex):
        raise ValueError(f"{expr!r} is not a real number (it gives {value:.6g})")
    if isinstance(value, int) and abs(value) > _EXACT:
        value = float(value)  # OverflowError beyond 1.8e308: reported by evaluate
    if isinstance(value, float) and not math.isfinite(value):
        raise ValueError(f"{expr!r} does not give a finite number (it gives {value})")
    return value


def _exponent(value, expr):
    """The exponent of a power, refused when it is a number larger than MAX_EXPONENT in size."""
    number = isinstance(value, (int, float)) or getattr(value, "is_Number", False)
    if number and not abs(float(value)) <= MAX_EXPONENT:
        raise ValueError(f"{expr!r} has an exponent {value:.6g} larger than {MAX_EXPONENT} in size")
    return value


def evaluate(expr, names):
    """Value of a table entry: a number, or an arithmetic expression (+ − * / **) over ``names``.

    ``names`` maps parameter names (and ``pi``) to numbers or to sympy symbols, so the same table gives the
    numeric arm and the symbolic one; where ``names`` also holds ``sin``, ``cos`` or ``sqrt``, those may be
    called. Anything else (other calls, attributes) is refused with a ValueError, and so is an expression
    longer than MAX_EXPRESSION_LENGTH characters, nested deeper than MAX_DEPTH, with an exponent beyond
    MAX_EXPONENT, or whose value (or an intermediate one) is not a finite real number.
    """
    if not isinstance(names, dict):
        raise TypeError(f"names must be a dict of parameter names and their values; got {type(names).__name__}")
    if isinstance(expr, bool) or not isinstance(expr, (int, float, str)):
        raise ValueError(f"expected a number or an expression string; got {expr!r:.80}")
    if not isinstance(expr, str):
        if not math.isfinite(expr):
            raise ValueError(f"must be a finite number; got {expr}")
        try:
            return _bounded(expr, expr)
        except OverflowError:
            raise ValueError(f"{expr:.6g} is too large for a float") from None
    if len(expr) > MAX_EXPRESSION_LENGTH:
        raise ValueError(f"{expr[:40]!r}… is {len(expr)} characters long; an expression may have at most "
                         f"{MAX_EXPRESSION_LENGTH}")

    def walk(node, depth):
        if depth > MAX_DEPTH:
            raise ValueError(f"{expr!r} nests its operations more than {MAX_DEPTH} deep")
        if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)) and not isinstance(node.value, bool):
            return _bounded(node.value, expr)
        if isinstance(node, ast.Name):
            if node.id not in names:
                known = ", ".join(sorted(names))
                raise ValueError(f"unknown name {node.id!r} in {expr!r}; known names: {known}")
            return names[node.id]
        if isinstance(node, ast.BinOp) and type(node.op) in _OPS:
            left, right = walk(node.left, depth + 1), walk(node.right, depth + 1)
            if isinstance(node.op, ast.Pow):
                _exponent(right, expr)
            return _bounded(_OPS[type(node.op)](left, right), expr)
        if isinstance(node, ast.UnaryOp) and type(node.op) in _OPS:
            return _OPS[type(node.op)](walk(node.operand, depth + 1))
        if (isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id in _FUNCTIONS
                and node.func.id in names and len(node.args) == 1 and not node.keywords):
            arg = walk(node.args[0], depth + 1)
            try:
                return _bounded(names[node.func.id](arg), expr)
            except ValueError as exc:
                raise ValueError(f"{expr!r}: {node.func.id}({arg:.6g}) is not defined ({exc})") from None
        raise ValueError(f"{expr!r} is not a plain arithmetic expression of numbers and parameter names")

    try:
        tree = ast.parse(expr, mode="eval")
    except SyntaxError as exc:
        raise ValueError(f"{expr!r} is not a valid expression ({exc.msg})") from None
    try:
        return walk(tree.body, 1)
    except ZeroDivisionError:
        raise ValueError(f"{expr!r} divides by zero") from None
    except OverflowError:
        raise ValueError(f"{expr!r} does not give a finite number (it overflows)") from None


def names():
    """Names of every robot in the catalogue (the files in ``data/robots``), sorted."""
    return sorted(path.name[:-5] for path in DATA_DIR.iterdir() if path.name.endswith(".toml") and path.is_file())


def path_of(name):
    """Path of the robot file for ``name`` (a catalogue name, or a path to a ``.toml`` file)."""
    if isinstance(name, bool) or not isinstance(name, (str, os.PathLike)):
        raise TypeError(f"name must be a robot's name (see robots.names()) or a path to a .toml file; got {name!r:.60}")
    candidate = Path(name)
    if candidate.suffix == ".toml":
        if not candidate.is_file():
            raise ValueError(f"robot file {candidate} does not exist")
        return candidate
    path = DATA_DIR.joinpath(f"{name}.toml")
    if not path.is_file():
        raise ValueError(f"unknown robot {name!r}; the catalogue has: {', '.join(names())}")
    return path


def read(name):
    """The parsed robot file (a dict), checked for its top-level structure; errors name the file.

    A file larger than MAX_FILE_BYTES, not UTF-8, not TOML or nested too deeply is refused with a ValueError.
    """
    if not isinstance(name, str) and not hasattr(name, "__fspath__"):
        raise TypeError(f"name must be a robot's name (robots.names()) or the path of a .toml file; got "
                        f"{type(name).__name__} {name!r:.60}")
    path = path_of(name)
    raw = path.read_bytes()
    if len(raw) > MAX_FILE_BYTES:
        raise ValueError(f"{path.name}: {len(raw)} bytes is too large for a robot file (at most {MAX_FILE_BYTES})")
    try:
        spec = tomllib.loads(raw.decode("utf-8"))
    except UnicodeDecodeError as exc:
        raise ValueError(f"{path.name}: not UTF-8 text (byte {raw[exc.start]:#04x} at offset {exc.start}); save it "
                         "as UTF-8") from None
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"{path.name}: not valid TOML ({exc})") from None
    except RecursionError:
        raise ValueError(f"{path.name}: not valid TOML for a robot file (arrays or tables nested too deeply)") from None
    fields(spec, _TOP_KEYS, ("title", "source", "links"), path.name)
    if not isinstance(spec["links"], list) or not spec["links"]:
        raise ValueError(f"{path.name}: 'links' must be a non-empty array of tables ([[links]])")
    first = spec.get("first_joint", 1)
    if isinstance(first, bool) or not isinstance(first, int) or not 0 <= first <= 99:
        raise ValueError(f"{path.name}: field 'first_joint' must be the number of the first joint (an integer, "
                         f"0 … 99); got {first!r:.40}")
    if not isinstance(spec.get("parameters", {}), dict):
        raise ValueError(f"{path.name}: 'parameters' must be a table ([parameters]) of name = value")
    spec["file"], spec["path"] = path.name, str(path)
    spec.setdefault("parameters", {})
    return spec


_NUMBERED = re.compile(r"^([A-Za-z]+)_?(\d+)$")
RESERVED_NAMES = ("pi", "sin", "cos", "sqrt") + tuple(f"q{i}" for i in range(10))


def symbol_name(name):
    """The name a parameter has as a symbol: 'a2' and 'a_2' both → 'a_2', so sympy prints the slides' a₂."""
    if not isinstance(name, str):
        raise TypeError(f"name must be a parameter's name (a str); got {type(name).__name__} {name!r:.40}")
    m = _NUMBERED.match(name)
    return f"{m.group(1)}_{m.group(2)}" if m else name


def _spec(spec):
    """``spec`` itself when it is a robot file as :func:`read` returns it; a TypeError otherwise."""
    if not isinstance(spec, dict) or not {"file", "links", "parameters"} <= set(spec):
        raise TypeError(f"spec must be a robot file as robots.read(name) returns it; got {type(spec).__name__} "
                        f"{spec!r:.60}")
    return spec


def parameters(spec, overrides):
    """The file's default parameters updated with ``overrides``; unknown, non-numeric, non-finite or clashing
    ones are errors."""
    if not isinstance(overrides, dict):
        raise TypeError(f"overrides must be a dict of parameter names and values; got {type(overrides).__name__}")
    values = dict(_spec(spec)["parameters"])
    seen = {}
    for key in values:
        if key in RESERVED_NAMES:
            raise ValueError(f"{spec['file']}: parameter {key!r} has a reserved name (reserved: pi, sin, cos, sqrt "
                             "and the joint variables q1, q2, …); rename it")
        other = seen.setdefault(symbol_name(key), key)
        if other != key:
            raise ValueError(f"{spec['file']}: parameters {other!r} and {key!r} would be the same symbol "
                             f"{symbol_name(key)}; rename one of them")
    for key, value in values.items():
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ValueError(f"{spec['file']}: parameter {key!r} must be a number; got {value!r}")
        try:
            values[key] = evaluate(value, {})
        except ValueError as exc:
            raise ValueError(f"{spec['file']}: parameter {key!r}: {exc}") from None
    unknown = set(overrides) - set(values)
    if unknown:
        listed = ", ".join(sorted(values)) or "none"
        raise ValueError(f"{spec.get('name', spec['file'])} has no parameter(s) {sorted(unknown)}; its parameters: "
                         f"{listed}")
    for key, value in overrides.items():
        if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
            raise ValueError(f"parameter {key!r} must be a number; got {value!r:.60}")
        try:
            values[key] = float(value)
        except OverflowError:  # an int beyond 1.8e308
            values[key] = math.inf
        if not math.isfinite(values[key]):
            raise ValueError(f"parameter {key!r} must be finite; got {value!r:.40}")
    return values


def link_rows(spec):
    """The ``[[links]]`` rows checked field by field; each error names the file, the link and the field."""
    rows = []
    for i, row in enumerate(_spec(spec)["links"], start=1):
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
    except (ValueError, TypeError, ZeroDivisionError, OverflowError) as exc:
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
    shape = lambda x: np.shape(np.array(x, dtype=object))  # noqa: E731 — a ragged list has one too
    if shape(R) != (3, 3) or shape(p) != (3,):
        raise ValueError(f"{where}: R must be 3×3 and p of length 3; got shapes {shape(R)}, {shape(p)}")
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
