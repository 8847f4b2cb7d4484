"""Grades as the LMSs import them: a roster joined on the exact file name, Canvas, Moodle,
Gradescope's results.json; and ``grade --format`` refusing what it cannot do before grading."""

from __future__ import annotations

import csv
import io
import json
import shutil
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from instructor import grade, lms  # noqa: E402
from instructor.source import Question  # noqa: E402

SOURCE = ROOT / "instructor" / "sources" / "01-circuits-and-mechanics.ipynb"
QUESTIONS = [Question("tau", 2.0, "", None), Question("G", 1.0, "", None)]


def row(file, tau, g, status="ok", reason=""):
    return grade.Row(file, {"tau": tau, "G": g}, 3.0, status, reason,
                     {"tau": "Correct: 0.001 s", "G": "s**2 is not equivalent"})


ROWS = [row("alice_1/ex.ipynb", 2.0, 1.0), row("=bob.ipynb", 2.0, 0.0),
        row("stray.ipynb", 1.0, 0.0)]


def write_roster(tmp_path, text: str) -> Path:
    path = tmp_path / "roster.csv"
    path.write_text(text, encoding="utf-8-sig")   # as a spreadsheet saves it, with a BOM
    return path


CANVAS_ROSTER = ('Student,ID,SIS User ID,SIS Login ID,Section,Email,file\n'
                 '"Smith, Alice",101,s1,alice,Sec 1,a@x,alice_1/ex.ipynb\n'
                 'Bob,102,s2,bob,Sec 1,b@x,=bob.ipynb\n'
                 'Carol,103,s3,carol,Sec 2,c@x,carol.ipynb\n')


def read(data: bytes) -> list[list[str]]:
    return list(csv.reader(io.StringIO(data.decode("utf-8"), newline="")))


def test_canvas_gets_its_columns_and_the_totals_joined_on_the_exact_file(tmp_path):
    roster = lms.read_roster(write_roster(tmp_path, CANVAS_ROSTER), lms.CANVAS_IDS)
    data, unlisted = lms.canvas(ROWS, roster, "Modeling 1 (55)")
    assert read(data) == [["Student", "ID", "SIS User ID", "SIS Login ID", "Section",
                           "Modeling 1 (55)"],
                          ["Smith, Alice", "101", "s1", "alice", "Sec 1", "3"],
                          ["Bob", "102", "s2", "bob", "Sec 1", "2"],
                          ["Carol", "103", "s3", "carol", "Sec 2", ""]]   # no submission
    assert unlisted == ["stray.ipynb"]


def test_moodle_gets_every_roster_column_but_file_and_the_grade(tmp_path):
    roster = lms.read_roster(write_roster(tmp_path, "Email address,file\n"
                                          "a@x,alice_1/ex.ipynb\nb@x,=bob.ipynb\n"))
    data, unlisted = lms.moodle(ROWS, roster, "Assignment 1")
    assert read(data) == [["Email address", "Assignment 1"], ["a@x", "3"], ["b@x", "2"]]
    assert unlisted == ["stray.ipynb"]


@pytest.mark.parametrize("text, need, words", [
    ("ID,name\n1,a.ipynb\n", lms.CANVAS_IDS, "no 'file' column"),
    ("Student,file\nA,a.ipynb\n", lms.CANVAS_IDS, "needs one of the columns ID"),
    ("ID,file\n1,a.ipynb\n2,a.ipynb\n", lms.CANVAS_IDS, "'a.ipynb' is listed twice")])
def test_a_roster_that_cannot_be_joined_is_refused(tmp_path, text, need, words):
    with pytest.raises(lms.RosterError, match=words):
        lms.read_roster(write_roster(tmp_path, text), need)


def test_gradescope_results_have_a_test_per_question_with_its_output():
    results = json.loads(lms.gradescope(row("x.ipynb", 2.0, 0.0, "error", "cell 3: NameError"),
                                        QUESTIONS))
    assert results["score"] == 2.0
    assert results["output"] == "2 of 3 points; the notebook ran: error (cell 3: NameError)"
    assert results["tests"] == [
        {"name": "tau", "score": 2.0, "max_score": 2.0, "status": "passed",
         "output": "Correct: 0.001 s"},
        {"name": "G", "score": 0.0, "max_score": 1.0, "status": "failed",
         "output": "s**2 is not equivalent"}]


def folder(tmp_path, *names) -> Path:
    subs = tmp_path / "subs"
    subs.mkdir()
    for name in names:
        (subs / name).write_text("{}")
    return subs


@pytest.mark.parametrize("extra, names, words", [
    (["--format", "canvas"], ["a.ipynb"], "--format canvas needs --roster"),
    (["--format", "gradescope"], ["a.ipynb", "b.ipynb"], "grades one submission, found 2"),
    (["--roster", "r.csv"], ["a.ipynb"], "--roster is for --format canvas or moodle"),
    (["--format", "moodle", "--roster", "missing.csv"], ["a.ipynb"], "cannot read the roster")])
def test_grade_refuses_a_format_it_cannot_fill_before_grading(tmp_path, capsys, extra, names,
                                                              words):
    start = time.monotonic()
    status = grade.main([str(folder(tmp_path, *names)), "--source", str(SOURCE),
                         "--out", str(tmp_path / "out"), *extra])
    assert status == 2
    assert words in capsys.readouterr().err
    assert time.monotonic() - start < 5


@pytest.mark.integration
def test_grade_writes_gradescope_results_for_one_submission(tmp_path):
    import nbformat
    subs = tmp_path / "submission"
    subs.mkdir()
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell("tau = 0.001"),
                                         nbformat.v4.new_code_cell('G = "s**2"')])
    nbformat.write(nb, subs / "hw.ipynb")
    status = grade.main([str(subs), "--source", str(SOURCE), "--out",
                         str(tmp_path / "results.json"), "--format", "gradescope",
                         "--timeout", "60", "--jobs", "1",
                         *([] if shutil.which("bwrap") else ["--unsafe-no-sandbox"])])
    assert status == 0
    results = json.loads((tmp_path / "results.json").read_text())
    assert results["score"] == 2
    tests = {t["name"]: t for t in results["tests"]}
    assert list(tests) == grade.load(SOURCE).names
    assert (tests["tau"]["score"], tests["tau"]["max_score"], tests["tau"]["status"]) == \
        (2, 2, "passed")
    assert tests["G"]["score"] == 0 and "s**2" in tests["G"]["output"]
    assert tests["pole"]["output"] == "no answer"
