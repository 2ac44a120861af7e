"""Issue 11, "a test suite that keeps it so": every public function of every module, given a bad argument, either
refuses it (ValueError, TypeError or SingularityError, with a message that names the argument) or returns a finite
result. Nothing returns nan or inf silently, nothing raises another exception, nothing hangs.

Each public callable has a valid call in ``CASES``; hypothesis replaces one argument at a time by a value of one
class of bad input (``CLASSES``): the wrong type, the wrong shape, nan, inf, complex, empty, 0-d, bool, huge, or a
wrong joint count. ``test_every_public_function_has_a_case`` keeps the list complete. Every call runs under
``signal.setitimer`` (which interrupts Python code) and a ``faulthandler`` watchdog (which ends the process with a
traceback if C code such as LAPACK hangs, instead of hanging the run for good).

The tally (inputs tried per class, and how each ended) is written to ``build/trust_tally.json`` and printed with
``-s``. Cases that still fail in modules being reworked by their owners are ``xfail(strict=True)``, with the reason.
"""

import collections
import copy
import dataclasses
import faulthandler
import importlib
import inspect
import json
import math
import os
import re
import signal
import subprocess
import sys
import textwrap
import warnings
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pytest
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st

import robmod
from robmod import (arm, clik, differential, dynamics, exercises, ik, objectives, orientation, plot,
                    robots, symbolic, trajectory, transforms)
from robmod.errors import DivergenceError, SingularityError

CLASSES = ("wrong type", "wrong shape", "nan", "inf", "complex", "empty", "0-d", "bool", "huge", "wrong joint count")
SECONDS = 20.0  # a call taking longer is a hang (Python code is interrupted)
WATCHDOG = 120.0  # … and if C code hangs, the process ends with a traceback after this
TALLY = collections.defaultdict(collections.Counter)  # class → outcome → count
BY_CASE = collections.defaultdict(lambda: collections.defaultdict(collections.Counter))  # case → class → outcome
FAILURES = collections.defaultdict(list)  # case → outcomes that break the contract
ROOT = Path(__file__).resolve().parents[1]


# ---------------------------------------------------------------------------------------------------------------
# Valid calls


class Lazy:
    """A valid argument made on first use (an arm, a model, a CLIK result), then reused."""

    def __init__(self, make):
        self.make, self.value, self.made = make, None, False

    def get(self):
        if not self.made:
            self.value, self.made = self.make(), True
        return self.value


def value_of(v):
    return v.get() if isinstance(v, Lazy) else v


def fresh(v):
    """A valid argument for one call: arrays, lists and dicts copied, so that no call sees another's edits."""
    v = value_of(v)
    if isinstance(v, (np.ndarray, list, tuple, dict)):
        try:
            return copy.deepcopy(v)
        except Exception:  # noqa: BLE001 — a dict of widgets, which cannot be copied: the same one then
            return v
    return v


ARM2 = Lazy(lambda: robots.load("two_link_planar"))
ARM3 = Lazy(lambda: robots.load("three_link_planar"))
ANTHRO = Lazy(lambda: robots.load("anthropomorphic"))
WRIST = Lazy(lambda: robots.load("spherical_wrist"))
SIX = Lazy(lambda: robots.load("anthropomorphic_spherical_wrist"))
SCARA = Lazy(lambda: robots.load("scara"))
SPHERICAL = Lazy(lambda: robots.load("spherical"))
MODEL = Lazy(lambda: dynamics.lagrange(ARM2.get()))
PHYS = Lazy(lambda: dynamics.physical(ARM2.get()))
J2 = Lazy(lambda: ARM2.get().jacobian([0.3, 0.9])[:2])
J36 = Lazy(lambda: SIX.get().jacobian([0.1, 0.4, -0.3, 0.2, 0.5, 0.1])[:3])  # 3 × 6: an inf here hangs LAPACK's SVD
J33 = Lazy(lambda: differential.task_jacobian(ARM3.get().jacobian([0.2, 0.5, -0.7]), "planar_pose"))
R = Lazy(lambda: orientation.rpy_to_rot([0.1, 0.2, 0.3]))
T4 = Lazy(lambda: transforms.homogeneous(R.get(), [0.1, 0.2, 0.3]))
LAW = Lazy(lambda: trajectory.sinusoidal(1.0, 0.1))
REF = Lazy(lambda: trajectory.constant([1.2, 0.5]))
SOLS = Lazy(lambda: ik.two_link_planar(ARM2.get(), [1.0, 1.0]))
BASE = Lazy(lambda: dynamics.base_parameters(MODEL.get()))
QID = Lazy(lambda: np.random.default_rng(0).normal(size=(20, 2)))
RESULT = Lazy(lambda: clik.simulate(ARM2.get(), REF.get(), [0.3, 0.9], task="planar_position", K=50, T=0.05,
                                    dt=1e-2))
EXPR = Lazy(lambda: symbolic.fkine(ARM2.get())[0, 3])
QTRAJ = Lazy(lambda: np.linspace([0.0, 0.5], [0.5, 1.0], 5))


def _notebook():
    import nbformat

    solution = "x = exercises.UNANSWERED\n### BEGIN SOLUTION\nx = 1.0\n### END SOLUTION"
    return nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(solution),
                                           nbformat.v4.new_code_cell("exercises.matrix(x, 1.0, 'x')")])


NOTEBOOK = Lazy(_notebook)


@dataclasses.dataclass
class Case:
    """A valid call of one public callable: ``target`` (a callable, or a factory of one), its arguments by name."""

    target: object  # None: the function the case's key names, looked up at each call (a rename fails one case only)
    args: dict
    aliases: dict = dataclasses.field(default_factory=dict)  # argument → other names a message may use for it
    kinds: dict = dataclasses.field(default_factory=dict)  # argument → kind, where the value does not tell it
    joints: tuple = ()  # arguments holding joint values (their last axis is n)
    verdicts: tuple = ()  # arguments of an exercise checker: a WrongAnswer/NotAnswered verdict is the right refusal
    fixed: tuple = ()  # arguments not varied
    factory: bool = False  # target() gives the callable (a method of a made object, a returned function)
    examples: int = 6  # hypothesis examples per class
    allow_inf: bool = False  # inf is a documented result (the length of a degenerate ellipsoid's axis)
    shapes: tuple = ()  # arguments of a checker that set the answer's shape: another shape is another valid exercise


def C(target, aliases=None, kinds=None, joints=(), verdicts=(), fixed=(), factory=False, examples=6, allow_inf=False,
      shapes=(), **args):
    return Case(target, args, aliases or {}, kinds or {}, tuple(joints), tuple(verdicts), tuple(fixed), factory,
                examples, allow_inf, tuple(shapes))


def F(**kw):
    """A case for the public function its key names (``"orientation.rotx": F(angle=0.3)``)."""
    return C(None, **kw)


def M(obj, method, **kw):
    """A case for a method of a made object."""
    return C(lambda: getattr(value_of(obj), method), factory=True, **kw)


Q2, Q3, Q6 = [0.3, 0.9], [0.2, 0.5, -0.7], [0.1, 0.4, -0.3, 0.2, 0.5, 0.1]

CASES = {
    # arm (lead)
    "arm.dh_matrix": F(a=1.0, d=0.0, c_theta=1.0, s_theta=0.0, c_alpha=1.0, s_alpha=0.0),
    "arm.cross": F(u=np.array([1.0, 0, 0]), v=np.array([0, 1.0, 0])),
    "arm.jacobian_column": F(revolute=True, z=np.array([0, 0, 1.0]), p=np.array([1.0, 0, 0]),
                             p_prev=np.zeros(3), kinds={"revolute": "flag"}),
    "arm.Link": F(a=0.5, alpha=0.0, d=0.1, theta=0.0, joint="R", qlim=(-1.0, 1.0)),
    "arm.SerialArm": F(links=Lazy(lambda: [arm.Link(a=1.0), arm.Link(a=0.5)]), base=np.eye(4),
                       tool=np.eye(4), name="x", first_joint=1, kinds={"links": "object", "first_joint": "count"}),
    "arm.SerialArm.check_q": M(ARM3, "check_q", q=Q3, joints=("q",)),
    "arm.SerialArm.with_base": M(ARM3, "with_base", base=T4),
    "arm.SerialArm.with_tool": M(ARM3, "with_tool", tool=T4),
    "arm.SerialArm.with_parameters": M(ARM3, "with_parameters", a1=0.4),
    "arm.SerialArm.dh_matrices": M(ARM3, "dh_matrices", q=Q3, joints=("q",)),
    "arm.SerialArm.fkine_all": M(ARM3, "fkine_all", q=Q3, joints=("q",)),
    "arm.SerialArm.fkine": M(ARM3, "fkine", q=Q3, joints=("q",)),
    "arm.SerialArm.jacobian": M(SIX, "jacobian", q=Q6, frame="base", joints=("q",)),
    "arm.SerialArm.points": M(ARM3, "points", q=Q3, joints=("q",)),
    "arm.SerialArm.skeleton": M(ARM3, "skeleton", q=Q3, joints=("q",)),
    "arm.SerialArm.random_q": M(ARM3, "random_q", size=4, seed=1, kinds={"size": "count", "seed": "count"}),
    "arm.SerialArm.file_table": M(ARM3, "file_table", key="links"),
    "arm.SerialArm.joint_ranges": M(ARM3, "joint_ranges"),
    "arm.SerialArm.reach": M(ARM3, "reach"),
    "arm.SerialArm.compiled": M(ARM2, "compiled"),
    # clik (lead)
    "clik.angle_axis_error": F(R_e=R, R_d=np.eye(3)),
    "clik.quaternion_error": F(R_e=R, R_d=np.eye(3)),
    "clik.nearest_euler_zyz": F(R=R, phi_ref=[0.1, 0.2, 0.3]),
    "clik.Task": F(name="pose", orientation_error="quaternion"),
    "clik.Result.summary": M(RESULT, "summary"),
    "clik.decoupled": F(arm=SIX, q0=Q6, K=50.0, T=0.02, dt=1e-2, joints=("q0",), examples=3,
                        ref=Lazy(lambda: trajectory.constant(np.r_[SIX.get().fkine(Q6)[:3, 3], 0.2, 0.6, 0.1]))),
    "clik.simulate": F(arm=ARM2, ref=REF, q0=Q2, scheme="inverse", task="planar_position", K=50.0,
                       T=0.05, dt=1e-2, joints=("q0",), examples=4),
    # differential (lead)
    "differential.jacobian_matrix": F(J=J36, name="J"),
    "differential.conditioning": F(ratio=0.5, what="J⁻¹", where=""),
    "differential.task_jacobian": F(J=Lazy(lambda: SIX.get().jacobian(Q6)), task="pose"),
    "differential.numerical_jacobian": F(arm=ARM3, q=Q3, h=1e-6, joints=("q",)),
    "differential.T_euler": F(phi=[0.1, 0.5, 0.3], representation="euler_zyz"),
    "differential.T_A": F(phi=[0.1, 0.5, 0.3], representation="euler_zyz"),
    "differential.euler_angles": F(R=R, representation="euler_zyz", branch="positive"),
    "differential.analytical_jacobian": F(arm=SIX, q=Q6, representation="euler_zyz",
                                          branch="positive", joints=("q",)),
    "differential.singular_values": F(J=J36),
    "differential.rank": F(J=J36),
    "differential.range_space": F(J=J36),
    "differential.null_space": F(J=J36),
    "differential.manipulability": F(J=J36),
    "differential.velocity_ellipsoid": F(J=J36),
    "differential.inverse": F(J=J33),
    "differential.pinv": F(J=J36),
    "differential.dls": F(J=J36, k=0.1),
    "differential.null_projector": F(J=J36),
    "differential.singularities": F(arm=ARM2, q=Q2, tol=1e-6, joints=("q",)),
    "differential.task_of": F(arm=ARM2),
    # dynamics
    "dynamics.parameter_labels": F(n=2, kinds={"n": "count"}),
    "dynamics.base_parameters": F(model=MODEL, samples=20, seed=0, kinds={"samples": "count", "seed": "count"},
                                  examples=3),
    "dynamics.BaseParameters.values": M(BASE, "values", params=Lazy(lambda: MODEL.get().params)),
    "dynamics.BaseParameters.combinations": M(BASE, "combinations", digits=4, kinds={"digits": "count"}),
    "dynamics.identify": F(model=MODEL, q=QID, qd=QID, qdd=QID, tau=QID, base=BASE, joints=("q", "qd", "qdd", "tau"),
                           examples=3),
    "dynamics.physical": F(arm=ARM2),
    "dynamics.physical_symbols": F(arm=ARM2, examples=3),
    "dynamics.dynamic_parameters": F(phys=PHYS),
    "dynamics.Model": F(arm=ARM2, derivation=Lazy(lambda: MODEL.get().symbolic), phys=PHYS,
                        examples=3),
    "dynamics.Model.with_parameters": M(MODEL, "with_parameters", ml2=60.0, examples=3),
    "dynamics.Model.in_physical_symbols": M(MODEL, "in_physical_symbols", expr=Lazy(lambda: MODEL.get().symbolic.g),
                                            examples=3),
    "dynamics.Model.B": M(MODEL, "B", q=Q2, joints=("q",)),
    "dynamics.Model.C": M(MODEL, "C", q=Q2, qd=[0.1, -0.2], joints=("q", "qd")),
    "dynamics.Model.g": M(MODEL, "g", q=Q2, joints=("q",)),
    "dynamics.Model.friction": M(MODEL, "friction", qd=[0.1, -0.2], joints=("qd",)),
    "dynamics.Model.regressor": M(MODEL, "regressor", q=Q2, qd=[0.1, -0.2], qdd=[0.3, 0.1], joints=("q", "qd", "qdd")),
    "dynamics.Model.inverse": M(MODEL, "inverse", q=Q2, qd=[0.1, -0.2], qdd=[0.3, 0.1], he=np.ones(6),
                                joints=("q", "qd", "qdd")),
    "dynamics.Model.contact": M(MODEL, "contact", q=Q2, he=np.ones(6), joints=("q",)),
    "dynamics.Model.forward": M(MODEL, "forward", q=Q2, qd=[0.1, -0.2], tau=[1.0, 2.0], he=np.ones(6),
                                joints=("q", "qd", "tau")),
    "dynamics.Model.kinetic_energy": M(MODEL, "kinetic_energy", q=Q2, qd=[0.1, -0.2], joints=("q", "qd")),
    "dynamics.Model.potential_energy": M(MODEL, "potential_energy", q=Q2, joints=("q",)),
    "dynamics.lagrange": F(arm=Lazy(lambda: robots.load("pendulum")), examples=3),
    "dynamics.integrate": F(model=MODEL, q0=Q2, qd0=[0.0, 0.0], T=0.02, dt=1e-2,
                            tau=np.array([1.0, 0.5]), method="rk4", he=np.ones(6), joints=("q0", "qd0", "tau"),
                            aliases={"T": ("T/dt",), "dt": ("T/dt",)}, examples=4),
    "dynamics.newton_euler": F(arm=ARM2, q=Q2, qd=[0.1, -0.2], qdd=[0.3, 0.1], phys=PHYS,
                               he=np.ones(6), joints=("q", "qd", "qdd")),
    # exercises (their checkers answer a bad answer with a verdict)
    "exercises.demo": F(checker=Lazy(lambda: exercises.matrix), answer=[1.0, 2.0], expected=[1.0, 2.0],
                        verdicts=("answer",), fixed=("checker",)),
    "exercises.matrix": F(answer=[1.0, 2.0], expected=[1.0, 2.0], what="q", verdicts=("answer",),
                          shapes=("expected",)),
    "exercises.rotation_matrix": F(answer=R, expected=R, what="R", verdicts=("answer",)),
    "exercises.elementary_rotation": F(function=Lazy(lambda: orientation.rotz), axis="z",
                                       verdicts=("function",), examples=3),
    "exercises.euler_zyz": F(R=R, answer=Lazy(lambda: orientation.rot_to_euler_zyz(R.get())),
                             verdicts=("answer",)),
    "exercises.quaternion": F(R=R, answer=Lazy(lambda: orientation.rot_to_quat(R.get())),
                              verdicts=("answer",)),
    "exercises.angle_axis": F(R=R, theta=Lazy(lambda: orientation.rot_to_angle_axis(R.get())[0]),
                              r=Lazy(lambda: orientation.rot_to_angle_axis(R.get())[1]), verdicts=("theta", "r")),
    "exercises.homogeneous_inverse": F(A=T4, answer=Lazy(lambda: transforms.inverse(
                                       T4.get())), verdicts=("answer",)),
    "exercises.dh_table": F(rows=[{"a": 1.0, "alpha": 0.0, "d": 0.0, "theta": 0.0, "joint": "R"},
                            {"a": 1.0, "alpha": 0.0, "d": 0.0, "theta": 0.0, "joint": "R"}],
                            robot=ARM2, samples=5, verdicts=("rows",), kinds={"rows": "object", "samples": "count"},
                            examples=3),
    "exercises.joint_torques": F(tau=Lazy(lambda: J2.get().T @ [1.0, 2.0]), J=J2,
                                 gamma=[1.0, 2.0], verdicts=("tau",), shapes=("J",)),
    "exercises.clik_gain": F(K=np.diag([50.0, 50.0]), m=2, verdicts=("K",), kinds={"m": "count"}),
    "exercises.clik_error": F(answer=1.0, errors=[1.0, 0.5, 0.1], verdicts=("answer",), shapes=("errors",)),
    "exercises.algorithm": F(function=Lazy(lambda: orientation.rotz), reference=Lazy(lambda: orientation.rotz),
                             inputs=[(0.1,), (0.2,)], verdicts=("function",), kinds={"inputs": "object"}, examples=3),
    "exercises.prediction": F(answer="a", actual="a", options={"a": "up", "b": "down"},
                              verdicts=("answer",), kinds={"options": "object"}),
    # ik
    "ik.equivalent": F(arm=ARM2, q1=Q2, q2=[0.3 + 2 * np.pi, 0.9], tol=1e-9, joints=("q1", "q2")),
    "ik.within_limits": F(arm=ARM2, sols=SOLS),
    "ik.two_link_planar": F(arm=ARM2, p=[1.0, 1.0], limits=False),
    "ik.three_link_planar": F(arm=ARM3, x=[0.8, 0.6, 0.3], limits=False,
                              aliases={"x": ("x = [p_x, p_y, φ]", "p_W")}),
    "ik.anthropomorphic": F(arm=ANTHRO, p=[0.5, 0.3, 0.4], limits=False),
    "ik.spherical_wrist": F(arm=WRIST, R=R, limits=False),
    "ik.anthropomorphic_spherical_wrist": F(arm=SIX,
                                            T=Lazy(lambda: SIX.get().fkine(Q6)), limits=False),
    "ik.scara": F(arm=SCARA, p=Lazy(lambda: SCARA.get().fkine([0.3, 0.4, 0.1, 0.2])[:3, 3]), phi=0.5,
                  limits=False),
    "ik.spherical": F(arm=SPHERICAL, p=[0.3, 0.2, 0.5], limits=False),
    # objectives (lead)
    "objectives.numeric_gradient": F(objective=Lazy(lambda: objectives.manipulability(
                                     ARM3.get())), q=Q3, h=1e-6, joints=("q",)),
    "objectives.manipulability": F(arm=ARM3, task="planar_position"),
    "objectives.manipulability(arm).value": C(lambda: objectives.manipulability(ARM3.get()).value, factory=True, q=Q3,
                                              joints=("q",)),
    "objectives.manipulability(arm).gradient": C(lambda: objectives.manipulability(ARM3.get()).gradient, factory=True,
                                                 q=Q3, joints=("q",)),
    "objectives.sines_squared": F(arm=ARM3, joints=(2, 3), kinds={"joints": "object"}),
    "objectives.joint_limits": F(arm=ARM3),
    "objectives.joint_limits(arm).gradient": C(lambda: objectives.joint_limits(ARM3.get()).gradient, factory=True,
                                               q=Q3, joints=("q",)),
    "objectives.obstacle": F(arm=ARM3, center=[0.5, 0.5], radius=0.1),
    "objectives.obstacle(arm).value": C(lambda: objectives.obstacle(ARM3.get(), [0.5, 0.5], 0.1).value, factory=True,
                                        q=Q3, joints=("q",)),
    # orientation
    "orientation.rotx": F(angle=0.3),
    "orientation.roty": F(angle=[0.3, 0.4]),
    "orientation.rotz": F(angle=0.3),
    "orientation.random_rotations": F(size=3, seed=1,
                                      kinds={"size": "count", "seed": "count"}),
    "orientation.skew": F(w=[0.1, 0.2, 0.3]),
    "orientation.unskew": F(S=Lazy(lambda: orientation.skew([0.1, 0.2, 0.3])), tol=1e-9),
    "orientation.is_rotation": F(R=R, tol=1e-6),
    "orientation.product": F(mats=Lazy(lambda: [R.get(), R.get().T]), frame="current",
                             kinds={"mats": "object"}),
    "orientation.compose": C(lambda R1, R2, frame="current": orientation.compose(R1, R2, frame=frame), R1=R,
                             R2=np.eye(3), frame="fixed"),
    "orientation.wrap": F(angle=[4.0, -4.0]),
    "orientation.euler_zyz_to_rot": F(phi=[0.1, 0.2, 0.3]),
    "orientation.rot_to_euler_zyz": F(R=R, branch="negative"),
    "orientation.rpy_to_rot": F(phi=[0.1, 0.2, 0.3]),
    "orientation.rot_to_rpy": F(R=R, branch="positive"),
    "orientation.angle_axis_to_rot": F(theta=0.4, r=[0.0, 0.6, 0.8]),
    "orientation.rot_to_angle_axis": F(R=R),
    "orientation.angle_axis_to_quat": F(theta=0.4, r=[0.0, 0.6, 0.8]),
    "orientation.quat_to_rot": F(Q=[0.5, 0.5, 0.5, 0.5]),
    "orientation.rot_to_quat": F(R=R),
    "orientation.quat_mul": F(Q1=[0.5, 0.5, 0.5, 0.5], Q2=[1.0, 0, 0, 0]),
    "orientation.quat_inv": F(Q=[0.5, 0.5, 0.5, 0.5]),
    # peers (lead)
    "peers.pinocchio_model": F(arm=ARM2, with_dynamics=True, kinds={"with_dynamics": "flag"},
                               examples=3),
    # plot
    "plot.axes": F(dim=2, figsize=(3.0, 3.0), kinds={"dim": "count"}, examples=3),
    "plot.frame": F(T=T4, scale=0.1, label="A", dim=3, kinds={"dim": "count"}, examples=3),
    "plot.arm": F(robot=ARM3, q=Q3, frames=True, joints=("q",), examples=3),
    "plot.solutions": F(robot=ARM2, sols=SOLS, examples=3),
    "plot.arm_workspace": F(robot=ARM3, q=Q3, samples=100, seed=0, kinds={"samples": "count", "seed": "count"},
                            joints=("q",), examples=3),
    "plot.jacobian_column": F(robot=ARM3, q=Q3, joint=2, scale=0.5, kinds={"joint": "count"}, joints=("q",),
                              examples=3),
    "plot.workspace": F(robot=ARM2, samples=100, seed=0, kinds={"samples": "count", "seed": "count"},
                        examples=3),
    "plot.rotation": F(R=R, label="R", examples=3),
    "plot.ellipse": F(center=[0.0, 0.0, 0.0], U=np.eye(2), lengths=[1.0, 0.5], examples=3),
    "plot.velocity_ellipse": F(robot=ARM2, q=Q2, scale=0.3, force=True, joints=("q",),
                               examples=3),
    "plot.clik_report": F(res=RESULT, arm=ARM2, examples=3),
    "plot.clik_compare": F(results=Lazy(lambda: [RESULT.get()]), labels=["a"],
                           quantity="position_error", kinds={"results": "object", "labels": "object"}, examples=3),
    "plot.animate": F(robot=ARM2, q=QTRAJ, frames=3, kinds={"frames": "count"}, joints=("q",),
                      examples=3),
    "plot.dh": F(robot=ARM2, q=Q2, joints=("q",), examples=3),
    "plot.ellipse_axes": F(robot=SIX, J=J36, scale=0.3, force=True),
    "plot.frame_indices": F(t=Lazy(lambda: np.linspace(0, 1, 5)), q=QTRAJ, frames=3,
                            kinds={"frames": "count"}, joints=("q",)),
    "plot.FrameDrawing": C(lambda T, scale=0.1: plot.FrameDrawing(plot.axes(3), T, scale), T=T4, scale=0.1, examples=3),
    "plot.FrameDrawing.update": M(Lazy(lambda: plot.FrameDrawing(plot.axes(3), T4.get())), "update", T=T4, examples=3),
    "plot.ArmDrawing": C(lambda robot, q: plot.ArmDrawing(robot, plot.axes(2), q), robot=ARM2, q=Q2, joints=("q",),
                         examples=3),
    "plot.ArmDrawing.update": M(Lazy(lambda: plot.ArmDrawing(ARM2.get(), plot.axes(2), Q2)), "update", q=Q2,
                                joints=("q",), examples=3),
    "plot.RotationDrawing": C(lambda R: plot.RotationDrawing(plot.axes(3), R), R=R, examples=3),
    "plot.EllipseDrawing": C(lambda center, U, lengths: plot.EllipseDrawing(plot.axes(2), center, U, lengths),
                             center=[0.0, 0.0], U=np.eye(2), lengths=[1.0, 0.5], examples=3),
    "plot.EllipseDrawing.update": M(Lazy(lambda: plot.EllipseDrawing(plot.axes(2), [0.0, 0.0], np.eye(2), [1.0, 0.5])),
                                    "update", center=[0.0, 0.0], U=np.eye(2), lengths=[1.0, 0.5], examples=3),
    "plot.ClikReport": F(res=RESULT, arm=ARM2, examples=3),
    "plot.arm_scene": F(robot=ARM3, q=Q3, frames=True, title="t", workspace=10, joints=("q",),
                        kinds={"workspace": "count"}, examples=3),
    "plot.rotation_scene": F(script="return {R: [1, 0, 0, 0, 1, 0, 0, 0, 1]};", title="t", examples=3),
    "plot.figure_scene": F(fig=Lazy(lambda: plot.ClikReport(RESULT.get(), ARM2.get()).fig), examples=3),
    "plot.ClikReport.update": M(Lazy(lambda: plot.ClikReport(RESULT.get(), ARM2.get())), "update", res=RESULT,
                                examples=3),
    # grading (the nbgrader contract of the exercises)
    "grading.exercise_pairs": F(nb=NOTEBOOK, kinds={"nb": "object"}),
    "grading.check_contract": F(nb=NOTEBOOK, name="ex", kinds={"nb": "object"}),
    "grading.mark": F(nb=NOTEBOOK, points=1, kinds={"nb": "object", "points": "count"}),
    # robots
    "robots.evaluate": F(expr="a1/2 + pi", names={"a1": 1.0, "pi": math.pi},
                         kinds={"expr": "object", "names": "object"},
                         aliases={"expr": ("expression", "must be a finite number")}),
    "robots.names": C(robots.names),
    "robots.path_of": F(name="two_link_planar", aliases={"name": ("robot",)}),
    "robots.read": F(name="two_link_planar", aliases={"name": ("robot",)}),
    "robots.symbol_name": F(name="a2"),
    "robots.parameters": F(spec=Lazy(lambda: robots.read("two_link_planar")), overrides={"a1": 0.5},
                           kinds={"spec": "object", "overrides": "object"}),
    "robots.link_rows": F(spec=Lazy(lambda: robots.read("two_link_planar")),
                          kinds={"spec": "object"}),
    "robots.load": F(name="two_link_planar", a1=0.5, aliases={"name": ("robot",)}),
    # statics
    "statics.joint_torques": F(J=J2, gamma=[1.0, 2.0], aliases={"gamma": ("γ",)}),
    "statics.unbalanced_forces": F(J=J36, tol=1e-10),
    "statics.force_ellipsoid": F(J=J36, allow_inf=True),
    # symbolic (lead)
    "symbolic.parameter_symbols": F(arm=ARM2, examples=3),
    "symbolic.parameter_values": F(arm=ARM2, examples=3),
    "symbolic.joint_symbols": F(arm=ARM2, examples=3),
    "symbolic.base": F(arm=ARM2, examples=3),
    "symbolic.tool": F(arm=ARM2, examples=3),
    "symbolic.expression": F(x=0.3, name="x", examples=3),
    "symbolic.rotx": F(a=0.3, examples=3),
    "symbolic.roty": F(a=0.3, examples=3),
    "symbolic.rotz": F(a=0.3, examples=3),
    "symbolic.skew": F(w=[1, 2, 3], examples=3),
    "symbolic.dh_matrix": F(a=1, alpha=0, d=0, theta=0, examples=3),
    "symbolic.dh_matrices": F(arm=ARM2, examples=3),
    "symbolic.simplify": F(M=Lazy(lambda: symbolic.fkine(ARM2.get())), kinds={"M": "object"},
                           examples=3),
    "symbolic.frames": F(arm=ARM2, base=True, examples=3),
    "symbolic.fkine": F(arm=ARM2, base=True, tool=True, examples=3),
    "symbolic.jacobian": F(arm=ARM2, examples=3),
    "symbolic.CompiledKinematics": F(arm=ARM2, examples=3),
    "symbolic.compact": F(expr=EXPR, arm=ARM2, kinds={"expr": "object"}, examples=3),
    "symbolic.from_compact": F(expr=Lazy(lambda: symbolic.compact(EXPR.get())),
                               kinds={"expr": "object"}, examples=3),
    "symbolic.equal": F(A=EXPR, B=EXPR, kinds={"A": "object", "B": "object"}, examples=3),
    "symbolic.latex": F(expr=EXPR, kinds={"expr": "object"}, examples=3),
    "symbolic.show": F(name="p_x", expr=EXPR, kinds={"expr": "object"}, examples=3),
    "symbolic.numeric": F(expr=EXPR, arm=ARM2, q=Q2, kinds={"expr": "object"}, joints=("q",),
                          examples=3),
    # trajectory
    "trajectory.sinusoidal": F(L=1.0, T=2.0),
    "trajectory.cubic": F(L=1.0, T=2.0),
    "trajectory.quintic": F(L=1.0, T=2.0),
    "trajectory.trapezoidal": F(L=1.0, T=2.0, vmax=0.75),
    "trajectory.sinusoidal(L, T).s": C(lambda: trajectory.sinusoidal(1.0, 2.0).s, factory=True, t=[0.0, 0.5, 1.0]),
    "trajectory.quintic(L, T).sddot": C(lambda: trajectory.quintic(1.0, 2.0).sddot, factory=True, t=0.5),
    "trajectory.trapezoidal(L, T).sdot": C(lambda: trajectory.trapezoidal(1.0, 2.0).sdot, factory=True, t=[0.1, 1.9]),
    "trajectory.Timing": F(s=np.sin, sdot=np.cos, sddot=np.sin, L=1.0, T=1.0),
    "trajectory.Reference": F(x=np.sin, xdot=np.cos, xddot=np.sin),
    "trajectory.Reference.components": M(Lazy(lambda: trajectory.constant([1.0, 2.0, 3.0])), "components", index=1,
                                         kinds={"index": "count"}),
    "trajectory.Reference.sample": M(Lazy(lambda: trajectory.segment([0.0, 0.0], [1.0, 1.0], LAW.get())), "sample",
                                     t=[0.0, 0.05, 0.1]),
    "trajectory.constant": F(x=[1.0, 2.0]),
    "trajectory.segment": F(p0=[0.0, 0.0], p1=[1.0, 1.0], timing=LAW),
    "trajectory.circle": F(center=[0.0, 0.0, 0.0], radius=0.5, timing=LAW, normal=[0.0, 0.0, 1.0],
                           start=[1.0, 0.0, 0.0]),
    "trajectory.rotation_about_axis": F(R0=R, axis=[0.0, 0.0, 1.0], timing=LAW),
    "trajectory.stack": C(lambda ref1, ref2: trajectory.stack(ref1, ref2), ref1=REF, ref2=REF,
                          aliases={"ref1": ("refs[0]",), "ref2": ("refs[1]",)}),
    "trajectory.minimum_time_trapezoidal": F(L=1.0, vmax=0.5, amax=1.0),
    "trajectory.via_velocities": F(times=[0.0, 1.0, 2.0], points=[[0.0, 0.0], [1.0, 2.0], [0.5, 1.0]], rule="spline"),
    "trajectory.via_points": F(times=[0.0, 1.0, 2.0], points=[[0.0, 0.0], [1.0, 2.0], [0.5, 1.0]],
                               velocities="heuristic"),
    "trajectory.angle_axis_path": F(R_i=R, R_f=Lazy(lambda: orientation.rpy_to_rot([0.5, -0.2, 0.7])), timing=LAW),
    "trajectory.pose_reference": C(lambda position, R_i: trajectory.pose_reference(position, trajectory.angle_axis_path(
        R_i, orientation.rpy_to_rot([0.5, -0.2, 0.7]), trajectory.cubic(1.0, 1.0))[:2]).sample([0.0, 0.5]),
        position=Lazy(lambda: trajectory.constant([0.1, 0.2, 0.3])), R_i=R),
    # transforms
    "transforms.homogeneous": F(R=R, p=[0.1, 0.2, 0.3]),
    "transforms.check": F(A=T4, name="A"),
    "transforms.inverse": F(A=T4),
    "transforms.apply": F(A=T4, points=[1.0, 2.0, 3.0]),
    "transforms.compose": C(lambda A1, A2, frame="current": transforms.compose(A1, A2, frame=frame), A1=T4,
                            A2=np.eye(4), frame="current"),
    # widgets
    "widgets.arm_sliders": F(arm=ARM2, q0=Q2, frames=True, workspace=10, joints=("q0",), kinds={"workspace": "count"},
                             examples=3),
    "widgets.jacobian_explorer": F(arm=ARM2, q0=Q2, task="planar_position", scale=0.3,
                                   force=False, joints=("q0",), examples=3),
    "widgets.rotation_explorer": F(angles=(0.5, 0.6, -0.3), representation="ZYZ Euler",
                                   examples=3),
    "widgets.clik_gains": F(arm=ARM2, gains={"K": (50.0, 10.0, 100.0)}, kinds={"gains": "object"},
                            run=lambda K=50.0: clik.simulate(ARM2.get(), REF.get(), Q2, task="planar_position", K=K,
                            T=0.05, dt=1e-2), examples=3),
    "widgets.target_sliders": F(arm=ARM2, solve=ik.two_link_planar, p0=[1.0, 1.0], z_axes=(1,), examples=3),
    "widgets.interactive_output": F(f=print, kinds={"controls": "object"}, examples=3,
                                    controls=Lazy(lambda: {"x": importlib.import_module("ipywidgets").FloatSlider()})),
}

#: Public callables with no case, and why: records the library builds from checked values, exceptions, verdicts.
EXEMPT = {
    "dynamics.Physical": "a record that dynamics.physical fills from the checked robot file",
    "dynamics.Derivation": "a record of the sympy derivation, built by dynamics.lagrange",
    "dynamics.Simulation": "a record of a run, built by dynamics.integrate",
    "dynamics.BaseParameters": "a record of the base parameters, built by dynamics.base_parameters",
    "dynamics.Identification": "a record of a least-squares identification, built by dynamics.identify",
    "ik.Solutions": "a record of the solutions, built by the ik solvers",
    "clik.Result": "a record of a run, built by clik.simulate",
    "objectives.Objective": "a record of two functions, built by the objectives",
    "errors.SingularityError": "an exception class",
    "errors.DivergenceError": "an exception class",
    "errors.RepresentationSingularityWarning": "a warning class",
    "errors.KinematicSingularityWarning": "a warning class",
    "errors.ConvergenceWarning": "a warning class",
    "exercises.Verdict": "the verdict exception of the checkers",
    "exercises.NotAnswered": "a verdict exception of the checkers",
    "exercises.WrongAnswer": "a verdict exception of the checkers",
    "exercises.student_versions": "writes notebooks to a directory (tested by tests/test_student_versions.py)",
    "grading.course": "sets up an nbgrader course on disk (tested by tests/test_student_versions.py)",
    "grading.run": "runs the nbgrader command line in a course directory",
    "grading.generate": "runs nbgrader generate_assignment in a course directory",
    "grading.student_versions": "writes notebooks to a directory (tested by tests/test_student_versions.py)",
    "grading.main": "the command line, python -m robmod.grading",
}

#: Cases that still break the contract, in modules their owners are reworking: {case: {class: why}}. Each is
#: xfail(strict=True): once fixed, it XPASSes and fails, so that its entry is deleted from tests/trust_xfail.json.
#: ``ROBMOD_TRUST_XFAIL=update pytest tests/test_trust.py`` rewrites that file from what the run found.
XFAIL_FILE = Path(__file__).with_name("trust_xfail.json")
XFAIL = json.loads(XFAIL_FILE.read_text(encoding="utf-8"))
OWNERS = {"arm": "lead", "clik": "lead", "differential": "lead", "objectives": "lead", "symbolic": "lead",
          "peers": "lead", "exercises": "exercises owner", "grading": "exercises owner", "widgets": "widgets owner",
          "plot": "plot owner", "robots.path_of": "packaging owner (path_of)"}
CHECK_Q = ("lead: arm.check_q computes np.shape(q) for its message before checking q (ragged input → numpy's raw "
           "'inhomogeneous shape' ValueError; an object whose conversion raises → its own error); "
           "_checks.vectors fills a '{shape}' in what= instead")


def _reason(key, broken):
    """The xfail reason of a case from its first broken example: its owner, the input, what happened."""
    owner = OWNERS.get(key) or OWNERS.get(key.split(".")[0])
    if owner is None and re.search("inhomogeneous shape|cannot be converted", broken):
        return CHECK_Q
    text = re.sub(r"<test_trust\.(\w+) object at 0x[0-9a-f]+>", r"\1()", broken)
    text = re.sub(r"\s+", " ", text).replace("refused without naming the argument", "message does not name it")
    return f"{owner or 'unowned: fix it'}: {text}"[:160]


# ---------------------------------------------------------------------------------------------------------------
# Bad values


JOINT_COUNT = {"q", "q0", "q1", "q2", "qd", "qd0", "qdd", "tau"}


def kind_of(case, name, value):
    """How an argument is varied: 'array' (numbers), 'count', 'choice' (a name), 'flag', or 'object'."""
    if name in case.kinds:
        return case.kinds[name]
    if isinstance(value, (bool, np.bool_)):
        return "flag"
    if isinstance(value, str):
        return "choice"
    if isinstance(value, (int, float, np.number, np.ndarray)) or (
            isinstance(value, (list, tuple)) and all(isinstance(v, (int, float, list, tuple)) for v in value)):
        return "array"
    return "object"


class Unconvertible:
    """An object whose conversion to an array raises."""

    def __array__(self, dtype=None, copy=None):
        raise RuntimeError("this object cannot be converted")


def _array_values(a, cls, n, joint):
    """Strategy of bad values of class ``cls`` for an argument whose valid value is the array ``a``."""
    shape = a.shape
    at = st.integers(0, max(a.size - 1, 0))

    def poke(value):
        def put(i):
            b = a.astype(complex if isinstance(value, complex) else float).copy()
            if b.size:
                b.flat[i] = value
            else:
                b = np.asarray(value)
            return b if b.ndim else b[()]
        return at.map(put)

    if cls == "wrong type":
        strings = np.full(shape, "0.5").tolist() if shape else "0.5"
        return st.sampled_from([None, "abc", strings, {"x": 1.0}, Unconvertible(), print, b"\x00\x01", object()])
    if cls == "wrong shape":
        options = [np.append(a, 0.5) if a.ndim <= 1 else np.concatenate([a, a[..., :1]], -1),
                   np.zeros(shape + (2,)), np.zeros((2,) + shape + (2,))]
        if a.ndim >= 1 and shape[-1] > 1:
            options += [a[..., :-1]]
        if a.ndim >= 1 and a.size > 1:
            options += [[np.ravel(a).tolist(), [1.0]]]  # ragged
        if a.ndim == 2 and shape[0] != shape[1]:
            options += [a.T]
        return st.sampled_from(options)
    if cls == "nan":
        return poke(np.nan)
    if cls == "inf":
        return st.sampled_from([np.inf, -np.inf]).flatmap(poke)
    if cls == "complex":
        return st.sampled_from([1j, 0.5 + 1e-3j, -2j]).flatmap(lambda c: poke(complex(np.ravel(a)[0] if a.size
                                                                                          else 0.0) + c))
    if cls == "empty":
        return st.sampled_from([[], np.empty((0,)), np.empty((0,) + shape), np.empty(shape[:-1] + (0,))])
    if cls == "0-d":
        first = float(np.ravel(a)[0]) if a.size else 0.0
        return st.sampled_from([np.array(first), np.float64(first), first])
    if cls == "bool":
        return st.sampled_from([True, False, np.asarray(a != 0), np.ones(shape, dtype=bool)])
    if cls == "huge":
        return st.sampled_from([1e300, 1e308, 10**400, -1e308]).flatmap(
            lambda h: st.sampled_from([a * 0 + h if not isinstance(h, int) else h, a * 1e300 if a.size else h]))
    if cls == "wrong joint count" and joint:
        fewer = [np.zeros(shape[:-1] + (n - 1,))] if n > 1 else []
        more = [np.zeros(shape[:-1] + (n + 1,)), np.zeros((3, n + 1)), np.zeros(shape[:-1] + (n + 3,))]
        return st.sampled_from(fewer + more)
    return None


def _other_values(kind, cls):
    """Strategy of bad values for a count, a name, a flag or an object."""
    if kind == "count":
        table = {"wrong type": [None, 1.5, "3", [1.5], print], "nan": [math.nan], "inf": [math.inf],
                 "complex": [3 + 1j], "bool": [True], "huge": [10**12, 10**30], "0-d": [np.array(2)],
                 "empty": [[], np.empty(0)], "wrong shape": [np.array([[2]])]}
    elif kind == "choice":
        table = {"wrong type": [None, 3, "nope", ["pose"], b"pose"], "empty": [""], "bool": [True]}
    elif kind == "flag":
        table = {"wrong type": ["yes", None, 2.5, np.array([True, False])], "nan": [math.nan]}
    else:
        table = {"wrong type": [None, "abc", 3.5, np.zeros(3), Unconvertible()], "empty": [[], ""], "bool": [True],
                 "nan": [math.nan], "complex": [1j]}
    return st.sampled_from(table[cls]) if cls in table else None


def strategies(case, cls):
    """The arguments that have bad values of class ``cls``, each with its strategy: {name: strategy}."""
    out = {}
    args = {k: value_of(v) for k, v in case.args.items()}
    for name, value in args.items():
        if name in case.fixed:
            continue
        kind = kind_of(case, name, value)
        joint = name in case.joints
        if kind == "array":
            a = np.asarray(value, dtype=float)
            s = _array_values(a, cls, a.shape[-1] if a.ndim else 1, joint)
        else:
            s = _other_values(kind, cls)
        if s is not None:
            out[name] = s
    return out


# ---------------------------------------------------------------------------------------------------------------
# Running a call


class Hang(Exception):
    """A call ran past SECONDS."""


def _alarm(signum, frame):
    raise Hang(f"still running after {SECONDS} s")


def finite(result, allow_inf=False, depth=0):
    """True when every number in ``result`` (arrays, tuples, dicts, records) is finite (or ±inf, if allowed)."""
    ok = (lambda x: ~np.isnan(x)) if allow_inf else np.isfinite  # noqa: E731
    if depth > 4:
        return True
    if isinstance(result, np.ndarray):
        return result.dtype.kind not in "fc" or bool(np.all(ok(result)))
    if isinstance(result, (float, complex, np.floating, np.complexfloating)):
        return bool(ok(result))
    if isinstance(result, (list, tuple)):
        return all(finite(r, allow_inf, depth + 1) for r in result)
    if isinstance(result, dict):
        return all(finite(r, allow_inf, depth + 1) for r in result.values())
    if dataclasses.is_dataclass(result) and not isinstance(result, type):
        return all(finite(getattr(result, f.name), allow_inf, depth + 1) for f in dataclasses.fields(result))
    return True


def resolve(key, case):
    """The callable a case calls: the function its key names, looked up now; a made object's method; a lambda."""
    if case.target is None:
        module, *path = key.split(".")
        obj = importlib.import_module(f"robmod.{module}")
        for attr in path:
            obj = getattr(obj, attr)
        return obj
    return case.target() if case.factory else case.target


def mentions(message, names, bad):
    """True when the message names the argument (or an alias), or quotes the bad string itself ("unknown robot 'x'")."""
    quoted = isinstance(bad, str) and len(bad) > 1 and repr(bad) in message
    return quoted or any(re.search(rf"(?<![\w]){re.escape(n)}(?![\w])", message) for n in names)


def call(key, case, name, bad):
    """Call ``case`` with argument ``name`` replaced by ``bad``: the outcome, and the message for a report."""
    target = resolve(key, case)
    kwargs = {k: fresh(v) for k, v in case.args.items()}
    kwargs[name] = bad
    names = (name, *case.aliases.get(name, ()))
    signal.signal(signal.SIGALRM, _alarm)
    signal.setitimer(signal.ITIMER_REAL, SECONDS)
    faulthandler.dump_traceback_later(WATCHDOG, exit=True)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            result = target(**kwargs)
    except Hang as exc:
        return "hung", str(exc)
    except exercises.Verdict as exc:
        return ("refused (verdict)" if name in case.verdicts else "raised a verdict for an argument not the "
                "student's"), str(exc)
    except DivergenceError as exc:
        if isinstance(exc.result, (dynamics.Simulation, clik.Result)):
            return "stopped, with err.result", str(exc)
        return "raised DivergenceError without err.result", str(exc)
    except (ValueError, TypeError) as exc:
        what = "SingularityError" if isinstance(exc, SingularityError) else type(exc).__name__
        if mentions(str(exc), names, bad):
            return "refused", f"{what}: {exc}"
        return "refused without naming the argument", f"{what}: {exc}"
    except Exception as exc:  # noqa: BLE001 — the point: any other exception breaks the contract
        return f"raised {type(exc).__name__}", str(exc)
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        faulthandler.cancel_dump_traceback_later()
        plt.close("all")
    if finite(result, case.allow_inf):
        return "returned a finite result", ""
    return "returned nan or inf", repr(result)[:200]


GOOD = {"refused", "refused (verdict)", "stopped, with err.result", "returned a finite result"}


# ---------------------------------------------------------------------------------------------------------------
# The tests


def _params():
    for key in CASES:
        for cls in CLASSES:
            why = XFAIL.get(key, {}).get(cls)
            marks = [pytest.mark.xfail(strict=True, reason=why)] if why else []
            yield pytest.param(key, cls, id=f"{key}-{cls}", marks=marks)


@pytest.mark.parametrize("key, cls", list(_params()))
def test_bad_input_is_refused_by_name_or_gives_a_finite_result(key, cls):
    case = CASES[key]
    try:
        resolve(key, case)
        options = strategies(case, cls)
    except Exception as exc:  # noqa: BLE001 — the valid call itself could not be made
        pytest.fail(f"the valid arguments of {key} could not be made: {type(exc).__name__}: {exc}")
    if not options:
        pytest.skip(f"{key} has no argument that takes a value of class {cls!r}")

    @settings(max_examples=case.examples, deadline=None, derandomize=True, database=None,
              phases=[Phase.explicit, Phase.generate], suppress_health_check=list(HealthCheck))
    @given(data=st.data())
    def check(data):
        name = data.draw(st.sampled_from(sorted(options)), label="argument")
        bad = data.draw(options[name], label="value")
        outcome, message = call(key, case, name, bad)
        if outcome.startswith("raised a verdict") and name in case.shapes and cls in ("wrong shape", "0-d"):
            outcome = "refused (verdict)"  # the exercise now asks for another shape: the student's answer is wrong
        TALLY[cls][outcome] += 1
        BY_CASE[key][cls][outcome] += 1
        if outcome not in GOOD:
            broken.append(f"{cls}: {name} = {_short(bad)} → {outcome}: {message[:200]}")

    broken = []
    check()  # every example runs (a broken one is collected, not raised), so that the tally counts them all
    FAILURES[key] += broken
    if broken:
        pytest.fail(f"{key}: {len(broken)} bad input(s) broke the contract:\n" + "\n".join(broken[:5]))


def _short(value):
    text = repr(value).replace("\n", " ")
    return text if len(text) <= 60 else text[:57] + "..."


def public_callables():
    """Every public function and class of every robmod module, as 'module.name'."""
    out = []
    for module_name in robmod._SUBMODULES:
        module = importlib.import_module(f"robmod.{module_name}")
        names = getattr(module, "__all__", None) or [n for n in vars(module) if not n.startswith("_")]
        for n in names:
            obj = getattr(module, n)
            if (inspect.isfunction(obj) or inspect.isclass(obj)) and obj.__module__ == module.__name__:
                out.append(f"{module_name}.{n}")
                if inspect.isclass(obj) and not issubclass(obj, BaseException):
                    out += [f"{module_name}.{n}.{m}" for m, f in vars(obj).items()
                            if not m.startswith("_") and inspect.isfunction(f)]
    return out


def test_every_case_is_a_public_callable():
    """A case whose function was renamed or removed is stale: rename or delete it."""
    public = set(public_callables())
    stale = [key for key, case in CASES.items() if case.target is None and key not in public]
    assert not stale, f"cases for callables that are no longer public: {stale}"


def test_every_xfail_is_a_case():
    assert set(XFAIL) <= set(CASES) and all(set(v) <= set(CLASSES) for v in XFAIL.values())


def test_every_public_function_has_a_case():
    """The suite covers every public function: a new one needs a case here (or a reason in EXEMPT)."""
    covered = set(CASES) | set(EXEMPT)
    missing = [name for name in public_callables() if name not in covered
               and not any(name.startswith(e + ".") for e in EXEMPT)]
    assert not missing, f"public callables without a case in tests/test_trust.py: {missing}"


@pytest.fixture(scope="module", autouse=True)
def tally():
    """Write the tally to build/trust_tally.json and print it (seen with -s) when the module is done."""
    yield
    if not TALLY:
        return
    out = ROOT / "build" / "trust_tally.json"
    out.parent.mkdir(exist_ok=True)
    classes = {cls: dict(TALLY[cls]) for cls in CLASSES if TALLY[cls]}
    total = sum(sum(c.values()) for c in classes.values())
    if os.environ.get("ROBMOD_TRUST_XFAIL") == "update":  # the cases this run did not try keep their entries
        table = {k: {c: why for c, why in v.items() if c not in BY_CASE.get(k, {})} for k, v in XFAIL.items()}
        for key, lines in FAILURES.items():
            for line in lines:
                cls, broken = line.split(": ", 1)
                table.setdefault(key, {}).setdefault(cls, _reason(key, broken))
        table = {k: v for k, v in table.items() if v and k in CASES}
        XFAIL_FILE.write_text(json.dumps(table, indent=1, ensure_ascii=False) + "\n", encoding="utf-8")
    by_case = {k: {c: dict(o) for c, o in v.items()} for k, v in BY_CASE.items()}
    out.write_text(json.dumps({"inputs": total, "classes": classes, "failures": FAILURES, "by_case": by_case},
                              indent=1, ensure_ascii=False), encoding="utf-8")
    print(f"\ntrust suite: {total} bad inputs tried ({out.relative_to(ROOT)})")
    for cls, outcomes in classes.items():
        print(f"  {cls:18s} " + ", ".join(f"{k}: {v}" for k, v in sorted(outcomes.items(), key=lambda kv: -kv[1])))


def test_numpy_older_than_2_fails_at_import_with_the_reason(tmp_path):
    """Issue 11: numpy 1.26 imported and ran robmod although the requirement is numpy ≥ 2."""
    fake = tmp_path / "numpy"
    fake.mkdir()
    (fake / "__init__.py").write_text('__version__ = "1.26.4"\n', encoding="utf-8")
    code = textwrap.dedent("""
        try:
            import robmod
        except ImportError as exc:
            print("ImportError:", exc)
        else:
            print("imported")
    """)
    env = {"PYTHONPATH": f"{tmp_path}:{ROOT / 'lib'}", "PATH": "/usr/bin:/bin"}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=60)
    assert "ImportError: robmod needs numpy >= 2.0; numpy 1.26.4 is installed" in out.stdout, out.stdout + out.stderr
    (fake / "__init__.py").write_text('__version__ = "2.1.0"\n', encoding="utf-8")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=60)
    assert out.stdout.strip() == "imported", out.stdout + out.stderr
