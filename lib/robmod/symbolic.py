"""The DH tables in sympy (book 2.8–2.9): A_i^{i-1}(q_i), T_n^0(q) simplified, shown as the slides show them.

The same robot file feeds the numeric arm and this one: parameter names become symbols (``a2`` → a₂),
revolute joints get ϑ_i and prismatic joints d_i, so a notebook *derives* the slide's matrix::

    >>> from robmod import robots, symbolic
    >>> T = symbolic.fkine(robots.load("three_link_planar"))
    >>> symbolic.compact(T[0, 3])
    a_1*c_1 + a_2*c_12 + a_3*c_123
"""

import math
import re

import numpy as np
import sympy as sp
from sympy.simplify.fu import TR10i

from .arm import dh_matrix as dh_rows
from .arm import jacobian_column
from ._checks import describe, flag, serial_arm
from .robots import evaluate, symbol_name

def parameter_symbols(arm):
    """Symbols of the robot file's parameters, keyed by the file's names: ``{'a2': a_2, ...}``."""
    serial_arm(arm)
    params = arm.parameters
    return {name: sp.Symbol(symbol_name(name), real=True) for name in params}


def parameter_values(arm):
    """The robot file's parameters as a substitution {symbol: value}, e.g. ``{a_1: 0.5, ...}`` (``expr.subs(...)``)."""
    serial_arm(arm)
    symbols = parameter_symbols(arm)
    return {symbols[k]: v for k, v in arm.parameters.items()}


def joint_symbols(arm):
    """The joint variables ϑ_i (revolute) and d_i (prismatic), numbered as on the slides."""
    serial_arm(arm)
    syms = []
    for i, link in enumerate(arm.links):
        k = i + arm.first_joint
        syms.append(sp.Symbol(f"theta_{k}" if link.revolute else f"d_{k}", real=True))
    taken = {s.name for s in parameter_symbols(arm).values()}
    clash = [s.name for s in syms if s.name in taken]
    if clash:
        raise ValueError(f"{arm.label}: joint variable(s) {clash} have the names of parameters")
    return syms


def _entries(arm):
    """Symbolic a, α, d, ϑ of every link, from the robot file when there is one, else from the numbers."""
    rows = arm.file_table("links")
    if rows is None:
        return [{f: sp.nsimplify(getattr(link, f), [sp.pi]) for f in ("a", "alpha", "d", "theta")}
                for link in arm.links]
    names = {"pi": sp.pi, **parameter_symbols(arm)}
    return [{f: sp.sympify(evaluate(row.get(f, 0), names), rational=True) for f in ("a", "alpha", "d", "theta")}
            for row in rows]


def _transform(table_or_matrix, arm):
    """The ``base`` or ``tool`` transform as a sympy Matrix (from the file's expressions where it has them)."""
    table = arm.file_table(table_or_matrix)
    if table is None:
        matrix = getattr(arm, table_or_matrix)
        return sp.Matrix(np.vectorize(lambda x: sp.nsimplify(x, [sp.pi]))(matrix).tolist())
    names = {"pi": sp.pi, **parameter_symbols(arm)}
    R = [[sp.sympify(evaluate(x, names), rational=True) for x in row] for row in table.get("R", np.eye(3).tolist())]
    p = [sp.sympify(evaluate(x, names), rational=True) for x in table.get("p", [0, 0, 0])]
    return sp.Matrix([R[0] + [p[0]], R[1] + [p[1]], R[2] + [p[2]], [0, 0, 0, 1]])


def base(arm):
    """T_0^b, the base transform of the robot file, as a sympy Matrix (identity when the file has none)."""
    serial_arm(arm)
    return _transform("base", arm)


def tool(arm):
    """T_e^n, the tool transform of the robot file, as a sympy Matrix (identity when the file has none)."""
    serial_arm(arm)
    return _transform("tool", arm)


def expression(x, name, shape=None):
    """``x`` as a sympy expression (``shape=None``) or a sympy Matrix of ``shape``; TypeError/ValueError naming
    ``name`` for what sympy cannot read (None, booleans, complex numbers, dicts, ragged nesting)."""
    expected = f"a sympy expression or a real number{'' if shape is None else ' matrix'}"
    if isinstance(x, np.ndarray) and x.ndim == 0:
        x = x.item()
    if x is None or isinstance(x, (bool, np.bool_, complex, dict, set, bytes)):
        raise TypeError(f"{name} must be {expected}; got {describe(x)}")
    try:
        if not isinstance(x, sp.Basic) and np.iscomplexobj(x):
            raise TypeError("complex")
        out = sp.Matrix(x) if shape is not None else sp.sympify(x)
    except Exception as exc:  # noqa: BLE001 — any object may come; sympy and numpy raise many kinds here
        raise TypeError(f"{name} must be {expected}; got {describe(x)} ({type(exc).__name__})") from None
    if shape is None and isinstance(out, (sp.MatrixBase, sp.NDimArray)):
        raise ValueError(f"{name} must be one expression (a scalar); got an array of shape {out.shape}")
    if shape is None and not isinstance(out, sp.Expr):
        raise TypeError(f"{name} must be {expected}; got {describe(x)}")
    entries = [out] if shape is None else list(out)
    odd = [e for e in entries if isinstance(e, sp.logic.boolalg.BooleanAtom) or not isinstance(e, sp.Expr)]
    if odd:
        raise TypeError(f"{name} must be {expected}; it contains {describe(odd[0])}")
    if any(e.has(sp.nan, sp.zoo, sp.oo, -sp.oo) for e in entries):
        raise ValueError(f"{name} must be finite; it contains nan or an infinity")
    if shape is not None and any(want is not None and want != got for want, got in zip(shape, out.shape, strict=True)):
        raise ValueError(f"{name} must be a matrix of shape {shape}; got shape {out.shape}")
    if shape is not None and 0 in out.shape:
        raise ValueError(f"{name} must not be empty; got shape {out.shape}")
    return out


def rotx(a):
    """R_x(a) in sympy, eq. (2.8)."""
    a = expression(a, "a")
    return sp.Matrix([[1, 0, 0], [0, sp.cos(a), -sp.sin(a)], [0, sp.sin(a), sp.cos(a)]])


def roty(a):
    """R_y(a) in sympy, eq. (2.7)."""
    a = expression(a, "a")
    return sp.Matrix([[sp.cos(a), 0, sp.sin(a)], [0, 1, 0], [-sp.sin(a), 0, sp.cos(a)]])


def rotz(a):
    """R_z(a) in sympy, eq. (2.6)."""
    a = expression(a, "a")
    return sp.Matrix([[sp.cos(a), -sp.sin(a), 0], [sp.sin(a), sp.cos(a), 0], [0, 0, 1]])


def skew(w):
    """S(ω) in sympy, eq. (3.9): S(ω) p = ω × p."""
    w = expression(w, "w", (3, 1))
    return sp.Matrix([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])


def dh_matrix(a, alpha, d, theta):
    """A_i^{i-1} = Rot_z(ϑ) Trans_z(d) Trans_x(a) Rot_x(α), eq. (2.52), in sympy (:func:`robmod.arm.dh_matrix`)."""
    a, alpha, d, theta = (expression(x, n) for x, n in ((a, "a"), (alpha, "alpha"), (d, "d"), (theta, "theta")))
    return sp.Matrix(dh_rows(a, d, sp.cos(theta), sp.sin(theta), sp.cos(alpha), sp.sin(alpha), assume_valid=True))


def dh_matrices(arm):
    """[A_1^0(q_1), …, A_n^{n-1}(q_n)] with the parameters as symbols, eq. (2.52) (:func:`robmod.arm.dh_matrix`)."""
    serial_arm(arm)
    out = []
    for q, link, e in zip(joint_symbols(arm), arm.links, _entries(arm), strict=True):
        theta = e["theta"] + q if link.revolute else e["theta"]
        d = e["d"] if link.revolute else e["d"] + q
        out.append(dh_matrix(e["a"], e["alpha"], d, theta))
    return out


def simplify(M):
    """Entry-wise trigonometric simplification (sums of joint angles collected: c_1 c_2 − s_1 s_2 → c_12)."""
    M = expression(M, "M", (None, None))
    return M.applyfunc(lambda x: sp.factor_terms(TR10i(sp.expand(x))))


def frames(arm, base=True):
    """[T_0, T_1^0, …, T_n^0]: every frame in the base frame (with T_0^b when ``base``), simplified step by step."""
    flag(base, "base")
    serial_arm(arm)
    T = _transform("base", arm) if base else sp.eye(4)
    out = [T]
    for A in dh_matrices(arm):
        T = simplify(T * A)
        out.append(T)
    return out


def fkine(arm, base=True, tool=True):
    """T_e^b(q) = T_0^b A_1^0 … A_n^{n-1} T_e^n, eq. (2.50), simplified; ``base``/``tool`` may be left out."""
    flag(base, "base"), flag(tool, "tool")
    serial_arm(arm)
    T = frames(arm, base)[-1]
    return simplify(T * _transform("tool", arm)) if tool else T


def _columns(arm, frames, p_e):
    """The columns of J from the frames 0 … n−1 and the end-effector position (:func:`robmod.arm.jacobian_column`)."""
    return [sp.Matrix(jacobian_column(link.revolute, F[:3, 2], p_e, F[:3, 3], True))
            for link, F in zip(arm.links, frames, strict=False)]


def jacobian(arm):
    """Geometric Jacobian J(q) in sympy, eq. (3.30): [z_{i-1} × (p_e − p_{i-1}); z_{i-1}] or [z_{i-1}; 0]."""
    serial_arm(arm)
    T = frames(arm)
    p_e = simplify(T[-1] * _transform("tool", arm))[:3, 3]
    return simplify(sp.Matrix.hstack(*_columns(arm, T[:-1], p_e)))


class CompiledKinematics:
    """Generated code for one arm: ``f(q)`` → (T_e 3 × 4, J 6 × n) in microseconds, for the CLIK loop and sliders.

    Made from the arm's own links, base and tool (the numbers of this arm object, not its robot file) through
    the one DH formula (:func:`robmod.arm.dh_matrix`) and the one Jacobian column
    (:func:`robmod.arm.jacobian_column`): the chain is multiplied out in sympy once, common subexpressions are
    shared and the result is compiled for Python floats. An arm does not change, so this cannot go stale; get
    it with ``arm.compiled()``. Agrees with ``arm.fkine`` and ``arm.jacobian`` to round-off (tested).
    """

    def __init__(self, arm):
        serial_arm(arm)
        q = sp.symbols(f"q0:{arm.n}", real=True)
        tape = []

        def bind(expr):
            """A name for each non-trivial intermediate, so the code is a short tape of assignments."""
            if expr.is_Atom or (expr.is_Mul and len(expr.args) == 2 and expr.args[0].is_Number
                                and expr.args[1].is_Atom):
                return expr
            name = sp.Symbol(f"x{len(tape)}", real=True)
            tape.append((name, expr))
            return name

        F = sp.Matrix(arm.base.tolist()).applyfunc(_number)
        frames, offsets = [F], []
        for qi, link, (a, d0, ca, sa) in zip(q, arm.links, _numbers(arm), strict=True):
            theta = qi + _number(link.theta) if link.revolute else _number(link.theta)
            d = d0 if link.revolute else d0 + qi
            ct, st = bind(sp.cos(theta)), bind(sp.sin(theta))
            F = (F * sp.Matrix(dh_rows(a, d, ct, st, ca, sa, assume_valid=True))).applyfunc(bind)
            frames.append(F)
            offsets.append(d)
        T = (F * sp.Matrix(arm.tool.tolist()).applyfunc(_number)).applyfunc(bind)
        J = sp.Matrix.hstack(*_columns(arm, frames[:-1], T[:3, 3])).applyfunc(bind)
        #: The tape: assignments from the joint names q0 … q{n-1} (one indented line each), then T_e's 12 entries
        #: (3 × 4, row-major) and J's 6 × n entries as Python expressions of the tape's names, for code that inlines it.
        self.body = [f"    {name} = {sp.pycode(expr)}" for name, expr in tape]
        self.T_code = [sp.pycode(x) for x in T[:3, :]]
        self.J_code = [[sp.pycode(x) for x in row] for row in J.tolist()]
        J_rows = ", ".join("[" + ", ".join(row) + "]" for row in self.J_code)
        source = "\n".join([f"def kinematics({', '.join(map(str, q))}):", *self.body,
                            f"    return [{', '.join(self.T_code)}], [{J_rows}]"])
        namespace = {"math": math}
        exec(compile(source, f"<robmod generated kinematics of {arm.label}>", "exec"), namespace)  # noqa: S102
        self.n, self.source, self.flat = arm.n, source, namespace["kinematics"]
        #: The same tape in JavaScript, the body of a function of ``values`` (the joint values) that returns
        #: ``{T: [T_0, T_1, …, T_n, T_e] each 3 × 4 row-major, d: [d_1 … d_n], J: 6 × n rows}``: what a live view
        #: draws in the browser (robmod.widgets), from the same formula.
        self.script = _javascript(q, tape, [*frames, T], offsets, J)

    def __call__(self, q):
        """(T_e[:3] as a 3 × 4 array, J as a 6 × n array) at one configuration ``q`` (n,)."""
        T, J = self.flat(*np.asarray(q, dtype=float).tolist())
        return np.array(T).reshape(3, 4), np.array(J)


def _javascript(q, tape, frames, offsets, J):
    """The body of a JavaScript function of ``values`` returning the frames, offsets d_i and J (see ``script``)."""
    js = sp.printing.jscode
    matrices = ", ".join("[" + ", ".join(js(x) for x in F[:3, :]) + "]" for F in frames)
    rows = ", ".join("[" + ", ".join(js(x) for x in row) + "]" for row in J.tolist())
    return "\n".join([f"const [{', '.join(map(str, q))}] = values;",
                      *(f"const {name} = {js(expr)};" for name, expr in tape),
                      f"return {{T: [{matrices}], d: [{', '.join(js(d) for d in offsets)}], J: [{rows}]}};"])


def _number(x):
    """A float as a sympy number, round-off removed (cos(π/2) = 6e-17 → 0, 0.9999999999999999 → 1)."""
    x = float(x)
    return sp.Integer(round(x)) if abs(x - round(x)) < 1e-14 else sp.Float(x)


def _numbers(arm):
    """a, d, cos α, sin α of every link as sympy numbers, round-off removed."""
    return [tuple(_number(x) for x in (link.a, link.d, math.cos(link.alpha), math.sin(link.alpha)))
            for link in arm.links]


def _short(angle, joints):
    """'12' for ϑ1 + ϑ2 (the slides' c_12, s_12), None for any other argument."""
    terms = sp.Add.make_args(sp.expand(angle))
    idx = [joints.get(t) for t in terms]
    if None in idx or len(set(idx)) != len(idx):
        return None
    return "".join(sorted(idx, key=int)) if all(len(i) == 1 for i in idx) else ",".join(sorted(idx, key=int))


def compact(expr, arm=None):
    """The slides' shorthand: cos(ϑ1 + ϑ2) → c_12, sin(ϑ3) → s_3 (for every ϑ_i symbol in ``expr``)."""
    expr = expression(expr, "expr") if not isinstance(expr, sp.MatrixBase) else expr
    expr = sp.sympify(expr)
    joints = {s: s.name.split("_", 1)[1] for s in expr.free_symbols if s.name.startswith("theta_")}

    def swap(f, letter):
        def rule(arg):
            key = _short(arg, joints)
            return sp.Symbol(f"{letter}_{key}", real=True) if key else f(arg)
        return rule

    return expr.replace(sp.cos, swap(sp.cos, "c")).replace(sp.sin, swap(sp.sin, "s"))


_SHORT = re.compile(r"^([cs])_(\d+|\d+(?:,\d+)+)$")


def from_compact(expr):
    """Inverse of :func:`compact`: c_12 → cos(ϑ1 + ϑ2), s_3 → sin(ϑ3), so a slide's matrix can be typed as printed."""
    expr = expression(expr, "expr") if not isinstance(expr, sp.MatrixBase) else expr
    expr = sp.sympify(expr)
    subs = {}
    for s in expr.free_symbols:
        m = _SHORT.match(s.name)
        if m:
            idx = m.group(2).split(",") if "," in m.group(2) else list(m.group(2))
            angle = sp.Add(*[sp.Symbol(f"theta_{i}", real=True) for i in idx])
            subs[s] = (sp.cos if m.group(1) == "c" else sp.sin)(angle)
    return expr.xreplace(subs)


def _matrix(x, name):
    """A sympy Matrix from a matrix, or a 1 × 1 one from a single expression."""
    if isinstance(x, (sp.MatrixBase, list, tuple)) or np.ndim(x) > 0:
        return expression(x, name, (None, None))
    return sp.Matrix([[expression(x, name)]])


def equal(A, B):
    """True when A and B agree identically (shorthand c_12, s_3 allowed in either), e.g. a derived T and a slide's."""
    A, B = _matrix(A, "A"), _matrix(B, "B")
    if A.shape != B.shape:
        raise ValueError(f"A and B must have the same shape; got {A.shape} and {B.shape}")
    diff = sp.Matrix(from_compact(sp.Matrix(A) - sp.Matrix(B)))
    for x in diff:
        x = sp.expand(sp.expand_trig(x))
        if x != 0 and sp.simplify(x) != 0:
            return False
    return True


def latex(expr):
    """LaTeX of ``expr`` in the slides' shorthand (c_12, s_3, ϑ_i), ready for ``display(Math(...))``."""
    expr = expression(expr, "expr") if not isinstance(expr, sp.MatrixBase) else expr
    expr = compact(expr)
    names = {s: r"\vartheta_{%s}" % s.name.split("_", 1)[1] for s in expr.free_symbols if s.name.startswith("theta_")}
    return sp.latex(expr, symbol_names=names)


def show(name, expr, names=None):
    """Display ``name = expr`` as LaTeX in the slides' shorthand (in a notebook); ``names`` renames symbols first."""
    if not isinstance(name, str):
        raise TypeError(f"name must be the LaTeX of the left-hand side (a str); got {describe(name)}")
    expr = expression(expr, "expr") if not isinstance(expr, sp.MatrixBase) else expr
    from IPython.display import Math, display

    display(Math(name + " = " + latex(sp.sympify(expr).xreplace(names or {}))))


def numeric(expr, arm, q):
    """Value of a symbolic expression at configuration ``q`` with the arm's parameter values (for checks)."""
    expr = expression(expr, "expr") if not isinstance(expr, sp.MatrixBase) else expr
    serial_arm(arm)
    q = arm.check_q(q)
    if q.ndim != 1:
        raise ValueError(f"q must be one configuration, shape ({arm.n},); got shape {q.shape}")
    values = parameter_values(arm)
    values.update(dict(zip(joint_symbols(arm), q.tolist(), strict=True)))
    f = sp.lambdify([], sp.sympify(expr).subs(values), modules="numpy")
    return np.asarray(f(), dtype=float)


__all__ = ["base", "CompiledKinematics", "compact", "dh_matrices", "dh_matrix", "equal", "expression", "fkine",
           "frames", "from_compact", "jacobian", "joint_symbols", "latex", "numeric", "parameter_symbols",
           "parameter_values", "rotx", "roty", "rotz", "show", "simplify", "skew", "tool"]
