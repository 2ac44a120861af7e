"""Grading a class with nbgrader: a temporary course from the fixture chapter, its student version, and a class of
four submissions autograded and exported, all offline (its own sqlite gradebook, no server, no exchange)."""

import csv
import re
from pathlib import Path

import pytest

nbformat = pytest.importorskip("nbformat")
pytest.importorskip("nbgrader", reason="nbgrader is an instructor's tool: pip install -r requirements-instructor.txt")

from fixtures.notebooks import checker_cells, errors, execute, shown  # noqa: E402

from robmod import grading  # noqa: E402

FIXTURE = Path(__file__).parent / "fixtures" / "exercises_demo.ipynb"
NAME = FIXTURE.stem
POINTS = {"ex1": 1, "ex2": 2, "ex3": 2}
SOLUTION = re.compile(r"^( *)### BEGIN SOLUTION\n.*?### END SOLUTION$", re.M | re.S)


@pytest.fixture(scope="module")
def course(tmp_path_factory):
    """The fixture as an nbgrader course, its assignment generated."""
    root = grading.course(tmp_path_factory.mktemp("course"), [FIXTURE])
    grading.generate(root)
    return root


def _release(course):
    return nbformat.read(course / "release" / NAME / f"{NAME}.ipynb", as_version=4)


def _instructor_but(grade_id, code):
    """The instructor's notebook with the solution of cell ``grade_id`` replaced by ``code`` (at its indentation)."""
    nb = nbformat.read(FIXTURE, as_version=4)
    cell = next(c for c in nb.cells if c.metadata.get("nbgrader", {}).get("grade_id") == grade_id)
    cell.source = SOLUTION.sub(lambda m: "\n".join(m.group(1) + line for line in code.split("\n")), cell.source)
    return nb


def test_the_fixture_follows_the_contract():
    pairs = grading.check_contract(nbformat.read(FIXTURE, as_version=4), FIXTURE.name)
    assert {check.metadata.nbgrader.grade_id: check.metadata.nbgrader.points for _, check in pairs} == POINTS


def test_the_contract_names_what_is_missing():
    nb = nbformat.read(FIXTURE, as_version=4)
    answer, check = grading.exercise_pairs(nb)[1]
    answer.source = answer.source.replace("Q_answer = exercises.UNANSWERED\n", "")
    answer.source += '\nprint(f"{eta:.4f}")'
    del check.metadata.nbgrader["points"]
    with pytest.raises(ValueError) as err:
        grading.check_contract(nb, "demo")
    assert "the checker reads Q_answer, which the solution sets between the markers" in str(err.value)
    assert "uses eta after ### END SOLUTION" in str(err.value)
    assert "points > 0" in str(err.value)


def test_mark_gives_exercise_pairs_their_metadata():
    nb = nbformat.read(FIXTURE, as_version=4)
    for cell in nb.cells:
        cell.metadata.pop("nbgrader", None)
    grading.mark(nb, points=3)
    assert [c.metadata.nbgrader["points"] for _, c in grading.check_contract(nb)] == [3, 3, 3]


def test_the_student_version_keeps_the_metadata_and_loses_the_solutions(course):
    source, release = nbformat.read(FIXTURE, as_version=4), _release(course)
    keys = ("grade_id", "points", "solution", "grade", "locked", "schema_version")
    meta = lambda nb: [{k: c.metadata.nbgrader.get(k) for k in keys} for c in nb.cells if "nbgrader" in c.metadata]  # noqa: E731
    assert meta(release) == meta(source) and len(meta(source)) == 6
    text = nbformat.writes(release)
    assert "BEGIN SOLUTION" not in text and "np.sqrt" not in text and "raise NotImplementedError" not in text
    assert all(not c.outputs for c in release.cells if c.cell_type == "code")
    assert (course / "gradebook.db").exists()


def test_the_blank_student_version_says_not_answered_in_one_line_per_checker(course):
    nb = execute(_release(course))
    for cell in checker_cells(nb):
        text = shown(cell)
        assert text.count("\n") == 1 and text.startswith("not answered yet: "), text
        assert "Traceback" not in text and "NameError" not in text
    assert set(errors(nb).values()) == {"NotAnswered"} and set(errors(nb)) == set(POINTS)


def _submissions(course):
    """Four students: the instructor's solutions, the blank student version, one wrong answer, one endless loop."""
    return {
        "instructor": nbformat.read(FIXTURE, as_version=4),
        "blank": _release(course),
        "wrong_quaternion": _instructor_but("ex2_answer", "Q_answer = np.array([1.0, 0.0, 0.0, 0.0])"),
        "endless_loop": _instructor_but("ex1_answer", "while True:\n    pass"),
    }


def test_autograde_a_class_and_export_the_grades(course):
    expected = {"instructor": ({}, 5.0), "blank": ({k: "NotAnswered" for k in POINTS}, 0.0),
                "wrong_quaternion": ({"ex2": "WrongAnswer"}, 3.0), "endless_loop": ({"ex1": "WrongAnswer"}, 4.0)}
    for student, nb in _submissions(course).items():
        target = course / "submitted" / student / NAME
        target.mkdir(parents=True)
        nbformat.write(nb, target / f"{NAME}.ipynb")
    grading.run(course, "autograde", NAME)
    grading.run(course, "export", "--to", str(course / "grades.csv"))
    with open(course / "grades.csv", newline="", encoding="utf-8") as fh:
        grades = {row["student_id"]: row for row in csv.DictReader(fh)}
    assert set(grades) == set(expected)
    for student, (raised, score) in expected.items():
        assert float(grades[student]["score"]) == score and float(grades[student]["max_score"]) == 5.0, student
        graded = nbformat.read(course / "autograded" / student / NAME / f"{NAME}.ipynb", as_version=4)
        assert errors(graded) == raised, student
        assert all(shown(cell).count("\n") == 1 for cell in checker_cells(graded)), student
    looped = next(c for c in checker_cells(nbformat.read(course / "autograded" / "endless_loop" / NAME /
                                                         f"{NAME}.ipynb", as_version=4)))
    assert "your function was still running after 3 s: is there a loop that never ends?" in shown(looped)
