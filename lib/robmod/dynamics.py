"""Manipulator dynamics (book Ch. 7): the Lagrange formulation in sympy, turned into a fast numeric model.

``lagrange(arm)`` derives, once, from the DH table and the robot file's ``[dynamics]`` section:
B(q) = Σ (m J_Pᵀ J_P + … + rotor terms), C(q, q̇) from the Christoffel symbols, g(q) = ∂U/∂q, and the regressor
Y(q, q̇, q̈) with τ = Y π (11 parameters per augmented link, Sec. 7.2.2). The numeric functions take the dynamic
parameters as arguments, so changing a mass or a gear ratio (``model.with_parameters``) costs nothing::

    >>> from robmod import robots, dynamics
    >>> model = dynamics.lagrange(robots.load("two_link_planar"))
    >>> model.B([0.0, 0.0]).round(3)            # book Sec. 7.3.2 values: b11 = 250.01, b12 = 48.5, b22 = 122.5
    array([[250.01,  48.5 ],
           [ 48.5 , 122.5 ]])

``newton_euler`` is an independent numeric recursion (Sec. 7.5) for cross-checks; ``integrate`` simulates
the direct dynamics (Euler as on the slides, or RK4) and reports kinetic and potential energy.
"""

from dataclasses import dataclass

import numpy as np

from . import robots as _robots
from ._checks import choice, fields

PARAMETER_NAMES = ("m", "m ℓCx", "m ℓCy", "m ℓCz", "Îxx", "Îxy", "Îxz", "Îyy", "Îyz", "Îzz", "Im")
_LINK_KEYS = {"mass", "com", "inertia", "motor_mass", "rotor_inertia", "gear_ratio", "viscous", "coulomb"}


@dataclass(frozen=True)
class Physical:
    """The physical data of the robot file's [dynamics]: per link i (arrays over links) and the gravity g₀."""

    mass: np.ndarray  # m_ℓi, link mass
    com: np.ndarray  # (n, 3) centre of mass of link i in frame i
    inertia: np.ndarray  # (n, 3, 3) inertia tensor of link i about its centre of mass, in frame i
    motor_mass: np.ndarray  # m_mi: the motor of joint i, at joint i (carried by link i−1)
    rotor_inertia: np.ndarray  # I_mi about the rotor axis
    gear_ratio: np.ndarray  # k_ri
    viscous: np.ndarray  # F_vi (joint side)
    coulomb: np.ndarray  # F_si (joint side)
    gravity: np.ndarray  # g₀ in the base frame


def _value(expr, names, where):
    try:
        return float(_robots.evaluate(expr, names))
    except (ValueError, TypeError, ZeroDivisionError) as exc:
        raise ValueError(f"{where}: {exc}") from None


def _dynamics_table(arm):
    spec = arm.spec or {}
    file = spec.get("file", arm.label)
    if "dynamics" not in spec:
        raise ValueError(f"{file}: no [dynamics] section — {arm.label} has no dynamic data (masses, inertias)")
    return spec["dynamics"], file


def physical_symbols(arm):
    """The [dynamics] data in sympy, in the file's parameter symbols: a :class:`Physical` of object arrays."""
    import sympy as sp

    from . import symbolic

    dyn, _ = _dynamics_table(arm)
    names = {"pi": sp.pi, **symbolic.parameter_symbols(arm)}
    ev = lambda x: sp.sympify(_robots.evaluate(x, names), rational=True)  # noqa: E731
    links = dyn.get("links", [])
    get = lambda key, default: np.array([ev(link.get(key, default)) for link in links], dtype=object)  # noqa: E731
    com = np.array([[ev(x) for x in link["com"]] for link in links], dtype=object)
    inertia = np.array([[[ev(x) for x in row] for row in link["inertia"]] for link in links], dtype=object)
    gravity = np.array([ev(x) for x in dyn.get("gravity", [0, 0, "-9.81"])], dtype=object)
    return Physical(mass=get("mass", 0), com=com, inertia=inertia, motor_mass=get("motor_mass", 0),
                    rotor_inertia=get("rotor_inertia", 0), gear_ratio=get("gear_ratio", 1), viscous=get("viscous", 0),
                    coulomb=get("coulomb", 0), gravity=gravity)


def physical(arm):
    """The robot file's [dynamics] section evaluated with the arm's parameters, checked (a :class:`Physical`)."""
    dyn, file = _dynamics_table(arm)
    names = {"pi": np.pi, **arm.spec["parameters"]}
    links = dyn.get("links", [])
    if len(links) != arm.n:
        raise ValueError(f"{file}: [dynamics] must have one [[dynamics.links]] per joint ({arm.n}); got {len(links)}")
    out = {k: [] for k in ("mass", "com", "inertia", "motor_mass", "rotor_inertia", "gear_ratio", "viscous", "coulomb")}
    for i, link in enumerate(links, start=1):
        where = f"{file}: dynamics link {i}"
        fields(link, _LINK_KEYS, ("mass", "com", "inertia"), where)
        com = np.array([_value(x, names, f"{where}, com") for x in link["com"]])
        inertia = np.array([[_value(x, names, f"{where}, inertia") for x in row] for row in link["inertia"]])
        if com.shape != (3,) or inertia.shape != (3, 3):
            raise ValueError(f"{where}: com must have 3 entries and inertia be 3×3; got {com.shape}, {inertia.shape}")
        if not np.allclose(inertia, inertia.T):
            raise ValueError(f"{where}: the inertia tensor must be symmetric; got {inertia.tolist()}")
        if np.min(np.linalg.eigvalsh(inertia)) < -1e-12:
            raise ValueError(f"{where}: the inertia tensor must be positive semi-definite; its eigenvalues are "
                             f"{np.round(np.linalg.eigvalsh(inertia), 6).tolist()}")
        m = _value(link["mass"], names, f"{where}, mass")
        if m < 0:
            raise ValueError(f"{where}: the mass must not be negative; got {m}")
        out["mass"].append(m)
        out["com"].append(com)
        out["inertia"].append(inertia)
        optional = (("motor_mass", 0), ("rotor_inertia", 0), ("gear_ratio", 1), ("viscous", 0), ("coulomb", 0))
        for key, default in optional:
            out[key].append(_value(link.get(key, default), names, f"{where}, {key}"))
    g = np.array([_value(x, names, f"{file}: dynamics gravity") for x in dyn.get("gravity", [0, 0, "-9.81"])])
    return Physical(**{k: np.array(v) for k, v in out.items()}, gravity=g)


def parameters(phys):
    """π (n × 11): per augmented link i (link i + the motor of joint i+1, at the origin of frame i) the mass,
    first moments m ℓ_C, inertia tensor Î about the origin of frame i, and the rotor inertia I_mi (Sec. 7.2.2)."""
    n = len(phys.mass)
    pi = np.zeros((n, 11), dtype=phys.mass.dtype)  # float, or object for sympy (physical_symbols)
    for i in range(n):
        m, r, IC = phys.mass[i], phys.com[i], phys.inertia[i]
        eye = np.eye(3, dtype=int) if pi.dtype == object else np.eye(3)  # exact in sympy
        I_o = IC + m * (r @ r * eye - np.outer(r, r))  # parallel axis to the frame origin (the motor: none)
        pi[i, 0] = m + (phys.motor_mass[i + 1] if i + 1 < n else 0)
        pi[i, 1:4] = m * r
        pi[i, 4:10] = I_o[0, 0], I_o[0, 1], I_o[0, 2], I_o[1, 1], I_o[1, 2], I_o[2, 2]
        pi[i, 10] = phys.rotor_inertia[i]
    return pi


def _derive(arm):
    """B, C, g, U and the regressor in sympy, with π and k_r as symbols (the expensive step: done once)."""
    import sympy as sp

    from . import symbolic

    n = arm.n
    q = symbolic.joint_symbols(arm)
    qd = [sp.Symbol(f"qd_{i + arm.first_joint}", real=True) for i in range(n)]
    qdd = [sp.Symbol(f"qdd_{i + arm.first_joint}", real=True) for i in range(n)]
    P = sp.Matrix(n, 11, lambda i, k: sp.Symbol(f"pi_{i + 1}_{k}", real=True))
    kr = [sp.Symbol(f"kr_{i + arm.first_joint}", real=True) for i in range(n)]
    g0 = sp.Matrix(list(physical_symbols(arm).gravity))  # in the file's symbols (g): an argument like the lengths
    T = [symbolic.simplify(F) for F in symbolic.frames(arm)]
    o, z, R = [F[:3, 3] for F in T], [F[:3, 2] for F in T], [F[:3, :3] for F in T]
    B, U = sp.zeros(n, n), 0
    for i in range(1, n + 1):
        Jo, JO = sp.zeros(3, n), sp.zeros(3, n)
        for j in range(1, i + 1):
            if arm.links[j - 1].revolute:
                Jo[:, j - 1] = z[j - 1].cross(o[i] - o[j - 1])
                JO[:, j - 1] = z[j - 1]
            else:
                Jo[:, j - 1] = z[j - 1]
        m, h = P[i - 1, 0], P[i - 1, 1:4].T
        Ixx, Ixy, Ixz, Iyy, Iyz, Izz = P[i - 1, 4:10]
        I_o = sp.Matrix([[Ixx, Ixy, Ixz], [Ixy, Iyy, Iyz], [Ixz, Iyz, Izz]])
        c = R[i] * h
        Sc = symbolic.skew(c)
        B += m * Jo.T * Jo - Jo.T * Sc * JO + JO.T * Sc * Jo + JO.T * R[i] * I_o * R[i].T * JO
        U += -(g0.T * (m * o[i] + c))[0]
        # rotor i, on link i−1: axial speed z_{i-1}ᵀ ω_{i-1} + k_ri q̇_i
        JO_prev = sp.zeros(3, n)
        for j in range(1, i):
            if arm.links[j - 1].revolute:
                JO_prev[:, j - 1] = z[j - 1]
        a = JO_prev.T * z[i - 1]
        a[i - 1] += kr[i - 1]
        B += P[i - 1, 10] * a * a.T
    sin2 = lambda e: e.is_Pow and e.exp == 2 and isinstance(e.base, sp.sin)  # noqa: E731
    pythagoras = lambda x: sp.expand(sp.expand(x).replace(sin2, lambda e: 1 - sp.cos(e.base.args[0]) ** 2))  # noqa: E731
    B = symbolic.simplify(B.applyfunc(pythagoras))  # sin² = 1 − cos², so that sin² + cos² = 1 cancels
    dB = [[[sp.diff(B[i, j], q[k]) for k in range(n)] for j in range(n)] for i in range(n)]
    C = sp.Matrix(n, n, lambda i, j: sum(sp.Rational(1, 2) * (dB[i][j][k] + dB[i][k][j] - dB[j][k][i]) * qd[k]
                                         for k in range(n)))
    C = symbolic.simplify(C)
    g = symbolic.simplify(sp.Matrix([sp.diff(U, qi) for qi in q]))
    tau = B * sp.Matrix(qdd) + C * sp.Matrix(qd) + g
    Y = tau.jacobian(list(P))  # τ is linear in π: Y = ∂τ/∂π exactly
    geometry = list(symbolic.parameter_symbols(arm).values())  # lengths a_i, d_i: arguments too
    return dict(q=q, qd=qd, qdd=qdd, P=P, kr=kr, geometry=geometry, B=B, C=C, g=g,
                U=symbolic.simplify(sp.Matrix([U]))[0], Y=Y)


def _numeric(expr, args, vector=False):
    """A batched numpy function of ``expr`` (a sympy Matrix, a column as a vector, or a scalar), CSE shared."""
    import sympy as sp

    shape = ((expr.shape[0],) if vector else expr.shape) if hasattr(expr, "shape") else ()
    entries = list(expr) if hasattr(expr, "shape") else [expr]
    f = sp.lambdify(args, entries, modules="numpy", cse=True)

    def evaluate(*values):
        flat = np.broadcast_arrays(*[np.asarray(x, dtype=float) for x in f(*values)])
        out = np.array(flat).reshape(shape + flat[0].shape)  # entries first, then the batch
        return np.moveaxis(out, tuple(range(len(shape))), tuple(range(-len(shape), 0))) if shape else out

    return evaluate


class Model:
    """The joint-space dynamic model B(q) q̈ + C(q, q̇) q̇ + F_v q̇ + F_s sgn(q̇) + g(q) = τ − Jᵀ(q) h_e, eq. (7.81)."""

    def __init__(self, arm, derivation, phys):
        self.arm, self.n, self.sym, self.phys = arm, arm.n, derivation, phys
        self.pi = parameters(phys)
        d = derivation
        self.geometry = [float(v) for v in arm.spec["parameters"].values()]
        G = d["geometry"]
        self._B = _numeric(d["B"], [d["q"], list(d["P"]), d["kr"], G])
        self._C = _numeric(d["C"], [d["q"], d["qd"], list(d["P"]), d["kr"], G])
        self._g = _numeric(d["g"], [d["q"], list(d["P"]), G], vector=True)
        self._U = _numeric(d["U"], [d["q"], list(d["P"]), G])
        self._Y = _numeric(d["Y"], [d["q"], d["qd"], d["qdd"], d["kr"], G])

    def with_parameters(self, **params):
        """The same model with robot-file parameters changed (e.g. ``ml2=60``, ``kr1=50``): no new derivation."""
        arm = _robots.load(self.arm.spec["path"], **{**self.arm.spec["parameters"], **params})
        return Model(arm, self.sym, physical(arm))

    def in_physical_symbols(self, expr):
        """A derived expression (e.g. ``model.sym["B"]``) with π written in the robot file's physical symbols."""
        P = self.sym["P"]
        pi = parameters(physical_symbols(self.arm))
        return expr.xreplace({P[i, k]: pi[i, k] for i in range(self.n) for k in range(11)})

    def _cols(self, x, name):
        x = self.arm.check_q(x, name)
        return x, [x[..., i] for i in range(self.n)]

    def _args(self):
        return list(self.pi.ravel()), list(self.phys.gear_ratio)

    def B(self, q):
        """Inertia matrix B(q), eq. (7.32): symmetric positive definite; ``(..., n)`` → ``(..., n, n)``."""
        _, qc = self._cols(q, "q")
        P, kr = self._args()
        return self._B(qc, P, kr, self.geometry)

    def C(self, q, qd):
        """C(q, q̇) from the Christoffel symbols c_ijk = ½(∂b_ij/∂q_k + ∂b_ik/∂q_j − ∂b_jk/∂q_i), eq. (7.45)."""
        _, qc = self._cols(q, "q")
        _, qdc = self._cols(qd, "qd")
        P, kr = self._args()
        return self._C(qc, qdc, P, kr, self.geometry)

    def g(self, q):
        """Gravity torques g(q) = (∂U/∂q)ᵀ, eq. (7.39)."""
        _, qc = self._cols(q, "q")
        return self._g(qc, list(self.pi.ravel()), self.geometry)

    def friction(self, qd):
        """F_v q̇ + F_s sgn(q̇): viscous and Coulomb friction at the joints."""
        qd = self.arm.check_q(qd, "qd")
        return self.phys.viscous * qd + self.phys.coulomb * np.sign(qd)

    def regressor(self, q, qd, qdd):
        """Y(q, q̇, q̈) with τ = Y π (friction and contact aside), eq. (7.81): ``(..., n, 11 n)``."""
        _, qc = self._cols(q, "q")
        _, qdc = self._cols(qd, "qd")
        _, qddc = self._cols(qdd, "qdd")
        return self._Y(qc, qdc, qddc, list(self.phys.gear_ratio), self.geometry)

    def inverse(self, q, qd, qdd, he=None):
        """Inverse dynamics τ = B q̈ + C q̇ + F_v q̇ + F_s sgn(q̇) + g + Jᵀ h_e, batched over trajectories."""
        q, qd, qdd = (np.asarray(x, dtype=float) for x in (q, qd, qdd))
        tau = (self.B(q) @ qdd[..., None])[..., 0] + (self.C(q, qd) @ qd[..., None])[..., 0] + self.g(q)
        return tau + self.friction(qd) + self.contact(q, he)

    def contact(self, q, he):
        """Jᵀ(q) h_e: the joint torques that balance a contact wrench h_e (6,) at the end-effector (0 without)."""
        if he is None:
            return 0.0
        J = self.arm.jacobian(q)
        return (np.swapaxes(J, -1, -2) @ np.asarray(he, dtype=float)[..., None])[..., 0]

    def forward(self, q, qd, tau, he=None):
        """Direct dynamics q̈ = B⁻¹(q)(τ − τ′), τ′ = C q̇ + F_v q̇ + F_s sgn(q̇) + g + Jᵀ h_e, eq. (7.111)."""
        q, qd, tau = (np.asarray(x, dtype=float) for x in (q, qd, tau))
        rest = (self.C(q, qd) @ qd[..., None])[..., 0] + self.g(q) + self.friction(qd) + self.contact(q, he)
        return np.linalg.solve(self.B(q), (tau - rest)[..., None])[..., 0]

    def kinetic_energy(self, q, qd):
        """T = ½ q̇ᵀ B(q) q̇, eq. (7.33)."""
        qd = np.asarray(qd, dtype=float)
        return 0.5 * np.einsum("...i,...ij,...j->...", qd, self.B(q), qd)

    def potential_energy(self, q):
        """U(q) = −Σ g₀ᵀ (m_i p_i + R_i m_i ℓ_Ci), eq. (7.36), up to a constant."""
        _, qc = self._cols(q, "q")
        return self._U(qc, list(self.pi.ravel()), self.geometry)


MAX_SYMBOLIC_JOINTS = 3  # beyond this the sympy derivation can take minutes: use newton_euler


def lagrange(arm):
    """The Lagrangian dynamic model of ``arm`` (a :class:`Model`); needs the robot file's [dynamics] section.

    The derivation is symbolic (seconds for up to three joints); an arm with more joints is refused with a
    ValueError that points to :func:`newton_euler`, which computes its inverse dynamics numerically.
    """
    phys = physical(arm)
    if arm.n > MAX_SYMBOLIC_JOINTS:
        raise ValueError(f"{arm.label} has {arm.n} joints: its symbolic Lagrangian would take minutes to derive "
                         f"(robmod derives up to {MAX_SYMBOLIC_JOINTS}); use dynamics.newton_euler(arm, q, qd, qdd) "
                         "for its inverse dynamics")
    return Model(arm, _derive(arm), phys)


@dataclass
class Simulation:
    """A direct-dynamics run on the grid t (N+1,): q, q̇, q̈, τ (N+1, n) and the energies T, U (N+1,)."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray
    kinetic: np.ndarray
    potential: np.ndarray

    @property
    def energy(self):
        """T + U, conserved in free motion without friction (to the integrator's accuracy)."""
        return self.kinetic + self.potential


def integrate(model, q0, qd0, T=1.0, dt=1e-3, tau=None, method="rk4", he=None):
    """Simulate q̈ = B⁻¹(τ − τ′) from (q0, q̇0) for 0 ≤ t ≤ T: Euler (as on the slides) or RK4; a :class:`Simulation`.

    ``tau`` is None (free motion), an array (n,) held constant, or a callable τ(t, q, q̇).
    """
    choice(method, ("euler", "rk4"), "method")
    q, qd = model.arm.check_q(q0, "q0").copy(), model.arm.check_q(qd0, "qd0").copy()
    if not (T > 0 and 0 < dt <= T):
        raise ValueError(f"need 0 < dt ≤ T; got T = {T}, dt = {dt}")
    if tau is None or not callable(tau):
        constant = np.zeros(model.n) if tau is None else np.asarray(tau, dtype=float)
        torque = lambda t, q, qd: constant  # noqa: E731
    else:
        torque = tau
    N = int(round(T / dt))
    t = np.arange(N + 1) * dt
    Q, QD, QDD, TAU = (np.empty((N + 1, model.n)) for _ in range(4))

    def f(tk, q, qd):
        return qd, model.forward(q, qd, torque(tk, q, qd), he)

    for k in range(N + 1):
        TAU[k] = torque(t[k], q, qd)
        Q[k], QD[k] = q, qd
        QDD[k] = f(t[k], q, qd)[1]
        if k == N:
            break
        if method == "euler":
            q, qd = q + dt * qd, qd + dt * QDD[k]
        else:
            k1 = (qd, QDD[k])
            k2 = f(t[k] + dt / 2, q + dt / 2 * k1[0], qd + dt / 2 * k1[1])
            k3 = f(t[k] + dt / 2, q + dt / 2 * k2[0], qd + dt / 2 * k2[1])
            k4 = f(t[k] + dt, q + dt * k3[0], qd + dt * k3[1])
            q = q + dt / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
            qd = qd + dt / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
    return Simulation(t, Q, QD, QDD, TAU, model.kinetic_energy(Q, QD), model.potential_energy(Q))


def newton_euler(arm, q, qd, qdd, phys=None, he=None):
    """Inverse dynamics by the recursive Newton–Euler algorithm in the base frame (Sec. 7.5), numeric.

    An independent computation (no sympy, no B or C): forward recursion of ω_i, ω̇_i, p̈_i, p̈_Ci from the
    base (with p̈_0 = −g₀), backward recursion of the forces and moments, rotors included (eq. 7.107–7.112).
    """
    phys = phys or physical(arm)
    q, qd, qdd = (arm.check_q(x, name) for x, name in ((q, "q"), (qd, "qd"), (qdd, "qdd")))
    if q.ndim > 1:
        return np.array([newton_euler(arm, *row, phys=phys, he=he) for row in zip(q, qd, qdd, strict=True)])
    n, F = arm.n, arm.fkine_all(q)
    o, z, R = F[:, :3, 3], F[:, :3, 2], F[:, :3, :3]
    kr, Im = phys.gear_ratio, phys.rotor_inertia
    # augmented link i: link i + the motor of joint i+1 (a point mass at o_i) + that rotor's axial inertia
    mass, com, inertia = np.zeros(n), np.zeros((n, 3)), np.zeros((n, 3, 3))
    for i in range(n):
        mm = phys.motor_mass[i + 1] if i + 1 < n else 0.0
        rc = R[i + 1] @ phys.com[i] + o[i + 1]  # centre of mass of link i, base frame
        mass[i] = phys.mass[i] + mm
        com[i] = (phys.mass[i] * rc + mm * o[i + 1]) / mass[i] if mass[i] > 0 else o[i + 1]
        inertia[i] = R[i + 1] @ phys.inertia[i] @ R[i + 1].T
        for m_, p_ in ((phys.mass[i], rc), (mm, o[i + 1])):  # parallel axis to the augmented centre of mass
            d = p_ - com[i]
            inertia[i] += m_ * (d @ d * np.eye(3) - np.outer(d, d))
        if i + 1 < n:
            inertia[i] += Im[i + 1] * np.outer(z[i + 1], z[i + 1])
    w, wd, a = np.zeros(3), np.zeros(3), -phys.gravity
    W, WD, AC, WDM = np.zeros((n, 3)), np.zeros((n, 3)), np.zeros((n, 3)), np.zeros((n, 3))
    for i in range(n):
        zi, r = z[i], o[i + 1] - o[i]
        WDM[i] = wd + kr[i] * qdd[i] * zi + kr[i] * qd[i] * np.cross(w, zi)  # rotor i, carried by link i−1
        if arm.links[i].revolute:
            w_new = w + qd[i] * zi
            wd_new = wd + qdd[i] * zi + qd[i] * np.cross(w, zi)
            a = a + np.cross(wd_new, r) + np.cross(w_new, np.cross(w_new, r))
        else:
            w_new, wd_new = w, wd
            a = a + qdd[i] * zi + 2 * qd[i] * np.cross(w, zi) + np.cross(wd, r) + np.cross(w, np.cross(w, r))
        w, wd = w_new, wd_new
        W[i], WD[i] = w, wd
        rc = com[i] - o[i + 1]
        AC[i] = a + np.cross(wd, rc) + np.cross(w, np.cross(w, rc))
    tau = np.zeros(n)
    f_next, mu_next = np.zeros(3), np.zeros(3)  # force and moment (about o_i) that link i+1 exerts… on link i
    if he is not None:
        he = np.asarray(he, dtype=float)
        f_next, mu_next = he[:3], he[3:] + np.cross(arm.fkine(q)[:3, 3] - o[n], he[:3])
    for i in reversed(range(n)):
        f = f_next + mass[i] * AC[i]
        r_c = com[i] - o[i]  # from o_{i-1} (joint i) to the centre of mass
        mu = (mu_next + np.cross(o[i + 1] - o[i], f_next) + np.cross(r_c, mass[i] * AC[i])
              + inertia[i] @ WD[i] + np.cross(W[i], inertia[i] @ W[i]))
        if i + 1 < n:  # gyroscopic action of rotor i+1 on link i
            mu = mu + kr[i + 1] * qdd[i + 1] * Im[i + 1] * z[i + 1] + kr[i + 1] * qd[i + 1] * Im[i + 1] * np.cross(
                W[i], z[i + 1])
        joint = mu @ z[i] if arm.links[i].revolute else f @ z[i]
        tau[i] = joint + kr[i] * Im[i] * WDM[i] @ z[i] + phys.viscous[i] * qd[i] + phys.coulomb[i] * np.sign(qd[i])
        f_next, mu_next = f, mu
    return tau
