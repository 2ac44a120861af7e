"""robots: the catalogue of robot files, parameter overrides, and clear errors for bad files."""

import math
import time

import numpy as np
import pytest

from robmod import robots

CATALOGUE = ["anthropomorphic", "anthropomorphic_spherical_wrist", "puma560", "scara", "scara_simplified",
             "spherical", "spherical_wrist", "stanford", "three_link_planar", "two_link_planar"]


def test_catalogue_has_every_slide_robot():
    assert set(CATALOGUE) <= set(robots.names())


@pytest.mark.parametrize("name", CATALOGUE)
def test_every_robot_loads_with_no_arguments_and_names_its_source(name):
    arm = robots.load(name)
    assert arm.title and arm.source and arm.name == name
    for key, value in arm.spec["parameters"].items():
        assert isinstance(value, float | int), key


def test_degrees_of_freedom_and_joint_types():
    expected = {"two_link_planar": "RR", "three_link_planar": "RRR", "anthropomorphic": "RRR",
                "spherical_wrist": "RRR", "anthropomorphic_spherical_wrist": "RRRRRR", "scara_simplified": "RR",
                "scara": "RRPR", "spherical": "RRP", "stanford": "RRPRRR", "puma560": "RRRRRR"}
    assert {name: robots.load(name).joint_types for name in expected} == expected


def test_parameters_are_overridden_by_name():
    arm = robots.load("three_link_planar", a1=0.5, a2=0.3, a3=0.3)
    assert np.allclose(arm.fkine([0, 0, 0])[:3, 3], [1.1, 0, 0])
    assert np.allclose(robots.load("three_link_planar").fkine([0, 0, 0])[:3, 3], [1.5, 0, 0])


def test_expressions_in_tables():
    arm = robots.load("three_link_planar")
    assert np.allclose(arm.qlim[2], [-3 * math.pi / 2, -math.pi / 2])
    assert np.isclose(robots.load("anthropomorphic").links[0].alpha, math.pi / 2)
    assert robots.evaluate("-a2/2 + pi**2", {"a2": 1.0, "pi": math.pi}) == pytest.approx(-0.5 + math.pi**2)


@pytest.mark.parametrize("expr, message", [
    ("__import__('os')", "not a plain arithmetic expression"),
    ("a2.real", "not a plain arithmetic expression"),
    ("b7 + 1", "unknown name 'b7'"),
    ("pi/", "not a valid expression"),
])
def test_evaluate_refuses_anything_but_arithmetic(expr, message):
    with pytest.raises(ValueError, match=message):
        robots.evaluate(expr, {"a2": 1.0, "pi": math.pi})


def test_unknown_robot_lists_the_catalogue():
    with pytest.raises(ValueError, match="unknown robot 'puma'; the catalogue has: anthropomorphic"):
        robots.load("puma")


def test_unknown_parameter_lists_the_known_ones():
    with pytest.raises(ValueError, match=r"three_link_planar has no parameter\(s\) \[.d4.\]; its parameters: .*a1, a2"):
        robots.load("three_link_planar", d4=0.1)
    with pytest.raises(ValueError, match="parameter 'a1' must be a number"):
        robots.load("three_link_planar", a1="long")


GOOD = """
title = "test arm"
source = "a test"
[parameters]
a1 = 1.0
[[links]]
joint = "R"
a = "a1"
alpha = 0
d = 0
"""


def write(tmp_path, text):
    path = tmp_path / "my_arm.toml"
    path.write_text(text, encoding="utf-8")
    return path


def test_a_file_outside_the_catalogue_loads_by_path(tmp_path):
    arm = robots.load(str(write(tmp_path, GOOD)))
    assert arm.n == 1 and np.isclose(arm.fkine([0.0])[0, 3], 1.0)


@pytest.mark.parametrize("edit, message", [
    (lambda t: t.replace('title = "test arm"\n', ""), r"my_arm.toml: missing field 'title'"),
    (lambda t: t.replace("alpha = 0\n", ""), r"my_arm.toml: link 1: missing field 'alpha'"),
    (lambda t: t.replace('joint = "R"', 'joint = "Q"'), r"my_arm.toml: link 1: field 'joint' must be 'R' or 'P'"),
    (lambda t: t.replace("alpha = 0", "alfa = 0"), r"my_arm.toml: link 1: unknown field\(s\) \['alfa'\]"),
    (lambda t: t.replace('a = "a1"', 'a = "a9"'), r"my_arm.toml: link 1, field 'a': unknown name 'a9'"),
    (lambda t: t.replace("a1 = 1.0", 'a1 = "one"'), r"my_arm.toml: parameter 'a1' must be a number"),
    (lambda t: t + "qlim = [1, 0]\n", r"my_arm.toml: link 1: qlim must be \[lower, upper\] with lower < upper"),
    (lambda t: t + "qlim = [1]\n", r"my_arm.toml: link 1, field 'qlim': must be \[lower, upper\]"),
    (lambda t: t + "[tool]\nR = [[1, 0], [0, 1]]\n", r"my_arm.toml: tool: R must be 3×3"),
    (lambda t: t + "[tool]\nR = [[1, 0, 0], [0, 1, 0], [0, 0, -1]]\n",
     r"my_arm.toml: the rotation part of tool must be a rotation matrix.*det R = -1"),
    (lambda t: t.replace("[[links]]", "[links]"), r"my_arm.toml: 'links' must be a non-empty array"),
    (lambda t: t + "colour = 'red'\n", r"link 1: unknown field\(s\) \['colour'\]"),
    (lambda t: "colour = 'red'\n" + t, r"my_arm.toml: unknown field\(s\) \['colour'\]"),
    (lambda t: t.replace("=", ":", 1), r"my_arm.toml: not valid TOML"),
])
def test_malformed_files_name_the_file_and_the_field(tmp_path, edit, message):
    with pytest.raises(ValueError, match=message):
        robots.load(str(write(tmp_path, edit(GOOD))))


def test_missing_file():
    with pytest.raises(ValueError, match="does not exist"):
        robots.load("/nonexistent/arm.toml")


HUGE = ["9**9**9", "10**10**10", "2**10000", "+".join(["1"] * 10_000), "(" * 150 + "1" + ")" * 150,
        "-" * 150 + "1", "a1" + "*a1" * 40, "1e200*1e200", "(-8)**0.5", "sqrt(-1)", "1/0", "2**0.5**-80"]


@pytest.mark.parametrize("expr", HUGE)
def test_the_evaluator_is_bounded(expr):
    """Issue 11: 9**9**9 did not return in 20 s, 2**10000 raised OverflowError, a 10⁴-term sum RecursionError."""
    start = time.perf_counter()
    with pytest.raises(ValueError):
        robots.evaluate(expr, {"a1": 1.0, "pi": math.pi, "sqrt": math.sqrt})
    assert time.perf_counter() - start < 0.5


@pytest.mark.parametrize("expr", HUGE[:4])
@pytest.mark.parametrize("place, where", [
    (lambda t, e: t.replace('a = "a1"', f'a = "{e}"'), r"my_arm.toml: link 1, field 'a': "),
    (lambda t, e: t + f'qlim = [0, "{e}"]\n', r"my_arm.toml: link 1, field 'qlim': "),
    (lambda t, e: t.replace("[parameters]", f'[singularities]\nelbow = "{e}"\n[parameters]'),
     r"my_arm.toml: singularities.elbow: "),
    (lambda t, e: t + f'[tool]\np = [0, 0, "{e}"]\n', r"my_arm.toml: tool.p: "),
])
def test_a_huge_expression_in_a_file_names_the_file_and_the_field(tmp_path, expr, place, where):
    start = time.perf_counter()
    with pytest.raises(ValueError, match=where):
        robots.load(str(write(tmp_path, place(GOOD, expr))))
    assert time.perf_counter() - start < 1.0


def test_non_utf8_bytes_name_the_file(tmp_path):
    """Issue 11: a bare UnicodeDecodeError came out."""
    path = tmp_path / "latin.toml"
    path.write_bytes(GOOD.replace("a test", "caf\xe9").encode("latin-1"))
    with pytest.raises(ValueError, match=r"latin.toml: not UTF-8 text \(byte 0xe9 at offset \d+\)"):
        robots.load(str(path))


@pytest.mark.parametrize("depth", [600, 100_000])
def test_deeply_nested_toml_names_the_file(tmp_path, depth):
    """Issue 11: a deeply nested TOML raised RecursionError."""
    start = time.perf_counter()
    with pytest.raises(ValueError, match="my_arm.toml: "):
        robots.load(str(write(tmp_path, GOOD + "qlim = " + "[" * depth + "]" * depth + "\n")))
    assert time.perf_counter() - start < 1.0


def test_a_huge_file_is_refused(tmp_path):
    with pytest.raises(ValueError, match="my_arm.toml: .* bytes is too large for a robot file"):
        robots.load(str(write(tmp_path, GOOD + "#" * robots.MAX_FILE_BYTES + "\n")))


@pytest.mark.parametrize("value, message", [("nan", "parameter 'a1': must be a finite number; got nan"),
                                            ("inf", "parameter 'a1': must be a finite number; got inf"),
                                            ("-inf", "parameter 'a1': must be a finite number; got -inf")])
def test_a_non_finite_parameter_is_refused(tmp_path, value, message):
    with pytest.raises(ValueError, match=f"my_arm.toml: {message}"):
        robots.load(str(write(tmp_path, GOOD.replace("a1 = 1.0", f"a1 = {value}"))))
    with pytest.raises(ValueError, match="parameter 'a1' must be finite; got nan"):
        robots.load("three_link_planar", a1=float("nan"))


@pytest.mark.parametrize("call, error, message", [
    (lambda: robots.load(None), TypeError, "name must be a robot's name"),
    (lambda: robots.read(3), TypeError, "name must be a robot's name"),
    (lambda: robots.evaluate("a1", None), TypeError, "names must be a dict"),
    (lambda: robots.parameters("spec", {}), TypeError, "spec must be a robot file"),
    (lambda: robots.link_rows({}), TypeError, "spec must be a robot file"),
    (lambda: robots.parameters(robots.read("three_link_planar"), None), TypeError, "overrides must be a dict"),
    (lambda: robots.load("three_link_planar", a1=1j), ValueError, "parameter 'a1' must be a number"),
])
def test_bad_arguments_are_refused_by_name(call, error, message):
    with pytest.raises(error, match=message):
        call()


def test_first_joint_is_checked(tmp_path):
    with pytest.raises(ValueError, match="my_arm.toml: field 'first_joint' must be the number of the first joint"):
        robots.load(str(write(tmp_path, 'first_joint = "one"\n' + GOOD)))
