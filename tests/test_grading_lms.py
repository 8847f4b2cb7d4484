"""Grades as the LMSs import them: a roster joined on the exact file name, or read from the
file names of a Canvas or Moodle download; Canvas, Moodle, Gradescope's results.json; and
``grade --format`` refusing what it cannot do before grading."""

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
    data, unlisted, absent = lms.canvas(ROWS, roster, "Modeling 1 (55)")
    assert read(data) == [["Student", "ID", "SIS User ID", "SIS Login ID", "Section",
                           "Modeling 1 (55)"],
                          ["Smith, Alice", "101", "s1", "alice", "Sec 1", "3"],
                          ["Bob", "102", "s2", "bob", "Sec 1", "2"]]
    assert unlisted == ["stray.ipynb"]
    # no submission: no row, so that the import leaves Carol's grade in Canvas as it is
    assert absent == ["Carol / 103 / s3 / carol / Sec 2 / c@x (file carol.ipynb)"]


# Canvas reads its header by position: Student first, ID second, Section the last student
# column before the assignments (instructure/canvas-lms, lib/gradebook_importer.rb)
@pytest.mark.parametrize("columns", ["ID", "SIS Login ID", "Section,SIS User ID,Student,ID"])
def test_canvas_always_gets_its_five_columns_in_its_order(tmp_path, columns):
    values = {"ID": "101", "SIS Login ID": "alice", "Section": "Sec 1", "SIS User ID": "s1",
              "Student": "Alice"}
    names = columns.split(",")
    roster = lms.read_roster(write_roster(tmp_path, f"{columns},file\n" + ",".join(
        values[n] for n in names) + ",alice_1/ex.ipynb\n"), lms.CANVAS_IDS)
    data, _, _ = lms.canvas(ROWS, roster, "HW 1 (12345)")
    header, line = read(data)
    assert header == ["Student", "ID", "SIS User ID", "SIS Login ID", "Section", "HW 1 (12345)"]
    assert line == [values[c] if c in names else "" for c in lms.CANVAS_COLUMNS] + ["3"]


def test_moodle_gets_every_roster_column_but_file_and_the_grade(tmp_path):
    roster = lms.read_roster(write_roster(tmp_path, "Email address,file\n"
                                          "a@x,alice_1/ex.ipynb\nb@x,=bob.ipynb\n"
                                          "c@x,carol.ipynb\nd@x,\n"))
    data, unlisted, absent = lms.moodle(ROWS, roster, "Assignment 1")
    # Moodle's CSV import makes an empty grade null, erasing it: carol and d get no row
    assert read(data) == [["Email address", "Assignment 1"], ["a@x", "3"], ["b@x", "2"]]
    assert unlisted == ["stray.ipynb"]
    assert absent == ["c@x (file carol.ipynb)", "d@x (no file)"]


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
    assert (results["visibility"], results["stdout_visibility"]) == ("visible", "hidden")
    assert results["tests"] == [
        {"name": "tau", "score": 2.0, "max_score": 2.0, "status": "passed",
         "output": "Correct: 0.001 s", "visibility": "visible"},
        {"name": "G", "score": 0.0, "max_score": 1.0, "status": "failed",
         "output": "s**2 is not equivalent", "visibility": "visible"}]


# Canvas's download: sortable name lower-cased with all but letters, digits and _ dropped,
# _LATE if late, user id, attachment id, the file's name (with -1 once resubmitted)
@pytest.mark.parametrize("file, student, user_id", [
    ("smithbob_12345_67890_hw01.ipynb", "smithbob", "12345"),
    ("núñezjosé_LATE_23456_78901_hw01-1.ipynb", "núñezjosé", "23456"),
    ("o_brienann_34567_89012_my_hw_2.ipynb", "o_brienann", "34567"),
    ("李小龙_45678_90123_作业.ipynb", "李小龙", "45678"),
    ("section-1/leeann_LATE_5_6_hw.IPYNB", "leeann", "5")])
def test_canvas_file_names_give_the_user_id_for_the_id_column(file, student, user_id):
    roster, unmatched = lms.roster_from_names([file], "canvas")
    assert roster == [{"file": file, "Student": student, "ID": user_id, "SIS User ID": "",
                       "SIS Login ID": "", "Section": ""}]
    assert unmatched == []


# Moodle's "download submissions in folders": full name (its _ made spaces), participant
# number, plugin; the file inside, in subfolders if the student uploaded them so
@pytest.mark.parametrize("file, name, number", [
    ("José Núñez_123456_assignsubmission_file_/hw01.ipynb", "José Núñez", "123456"),
    ("Anne Marie O'Neil_7_assignsubmission_file_/work/hw 1.ipynb", "Anne Marie O'Neil", "7"),
    ("Participant_991_assignsubmission_file_/hw.ipynb", "Participant", "991")])   # blind marking
def test_moodle_folder_names_give_the_participant_for_the_grading_worksheet(file, name, number):
    roster, unmatched = lms.roster_from_names([file], "moodle", modified="2026-12-17T10:00:00")
    assert roster == [{"file": file, "Identifier": f"Participant {number}", "Full name": name,
                       "Last modified (grade)": "2026-12-17T10:00:00"}]
    assert unmatched == []


@pytest.mark.parametrize("lms_name, file", [
    ("canvas", "hw01.ipynb"), ("canvas", "smithbob_hw01.ipynb"),
    ("canvas", "anon_x7k2q_123_hw.ipynb"),            # anonymous grading: no user id
    ("canvas", "smithbob_12345_hw01.ipynb"),          # no attachment id
    ("canvas", "José Núñez_123456_assignsubmission_file_/hw01.ipynb"),
    ("moodle", "smithbob_12345_67890_hw01.ipynb"), ("moodle", "hw01.ipynb"),
    ("moodle", "Bob_assignsubmission_file_/hw.ipynb"),
    ("moodle", "Bob Lee_12_assignsubmission_onlinetext_/hw.ipynb")])
def test_a_name_that_does_not_match_is_returned_never_guessed(lms_name, file):
    assert lms.roster_from_names([file], lms_name) == ([], [file])


def test_two_submissions_of_one_student_are_refused_naming_them():
    files = ["smithbob_12345_1_hw.ipynb", "leeann_777_3_hw.ipynb", "smithbob_12345_2_hw-1.ipynb"]
    with pytest.raises(lms.RosterError, match=r"more than one submission for one student.*"
                       r"id 12345: smithbob_12345_1_hw\.ipynb, smithbob_12345_2_hw-1\.ipynb$"):
        lms.roster_from_names(files, "canvas")


def test_an_lms_without_a_name_pattern_is_refused():
    with pytest.raises(lms.RosterError,
                       match="lms must be one of canvas, moodle, got 'blackboard'"):
        lms.roster_from_names(["a.ipynb"], "blackboard")


def test_names_feed_canvas_and_moodle_imports_as_a_roster_would():
    rows = [row("smithbob_LATE_101_9_ex.ipynb", 2.0, 1.0), row("stray.ipynb", 1.0, 0.0)]
    roster, _ = lms.roster_from_names([r.file for r in rows], "canvas")
    data, unlisted, absent = lms.canvas(rows, roster, "Modeling 1 (55)")
    assert read(data) == [[*lms.CANVAS_COLUMNS, "Modeling 1 (55)"],
                          ["smithbob", "101", "", "", "", "3"]]
    assert (unlisted, absent) == (["stray.ipynb"], [])
    rows = [row("Bob Lee_12_assignsubmission_file_/ex.ipynb", 0.0, 1.0)]
    roster, _ = lms.roster_from_names([r.file for r in rows], "moodle", modified="2026-12-17")
    data, _, _ = lms.moodle(rows, roster, lms.MOODLE_GRADE)
    assert read(data) == [[*lms.MOODLE_WORKSHEET, "Grade"],
                          ["Participant 12", "Bob Lee", "2026-12-17", "1"]]


def folder(tmp_path, *names) -> Path:
    subs = tmp_path / "subs"
    subs.mkdir()
    for name in names:
        (subs / name).write_text("{}")
    return subs


@pytest.mark.parametrize("extra, names, words", [
    (["--format", "canvas"], ["a.ipynb"], "--format canvas needs --roster or --roster-from-names"),
    (["--format", "canvas", "--roster", "r.csv", "--roster-from-names"], ["a.ipynb"],
     "--roster and --roster-from-names exclude each other"),
    (["--roster-from-names"], ["a.ipynb"], "--roster-from-names is for --format canvas or moodle"),
    (["--format", "moodle", "--roster-from-names", "--column", "A1"], ["a.ipynb"],
     "--column is not for --format moodle --roster-from-names"),
    (["--format", "canvas", "--roster-from-names"], ["lee_7_1_a.ipynb", "lee_7_2_a-1.ipynb"],
     "more than one submission for one student (keep one notebook per student in the folder "
     "and grade again): id 7: lee_7_1_a.ipynb, lee_7_2_a-1.ipynb"),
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


@pytest.mark.parametrize("option, value", [("--timeout", "0"), ("--cell-timeout", "-1"),
                                           ("--check-timeout", "nan")])
def test_a_time_limit_that_is_not_positive_is_refused_by_name(tmp_path, capsys, option, value):
    with pytest.raises(SystemExit):
        grade.main([str(folder(tmp_path, "a.ipynb")), "--source", str(SOURCE), option, value])
    assert f"argument {option}: must be > 0 [s], got {value}" in capsys.readouterr().err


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


@pytest.mark.integration
def test_grade_warns_of_canvas_s_column_and_leaves_out_students_without_a_submission(
        tmp_path, capsys):
    subs = tmp_path / "subs"
    (subs / "ann.ipynb").mkdir(parents=True)   # a row (invalid, 0 points) with no kernel
    roster = write_roster(tmp_path, "ID,file\n101,ann.ipynb\n102,ben.ipynb\n")
    status = grade.main([str(subs), "--source", str(SOURCE), "--out", str(tmp_path / "c.csv"),
                         "--format", "canvas", "--roster", str(roster), "--jobs", "1",
                         *([] if shutil.which("bwrap") else ["--unsafe-no-sandbox"])])
    assert status == 0
    assert read((tmp_path / "c.csv").read_bytes()) == [
        [*lms.CANVAS_COLUMNS, SOURCE.stem], ["", "101", "", "", "", "0"]]   # no row for 102
    err = capsys.readouterr().err
    assert ("WARNING: no submission graded for 102 (file ben.ipynb): left out of "
            f"{tmp_path / 'c.csv'}, so the import leaves the grade in the LMS as it is") in err
    warning = ("WARNING: --format canvas without --column: the grades go in a column named "
               f"'{SOURCE.stem}' (the source's name). Canvas matches an assignment by its "
               "column header exactly as in Canvas's gradebook export, the title and the "
               'assignment id in parentheses, e.g. "HW 1 (12345)"; any other header makes '
               "Canvas create a new assignment. Pass --column with the header of your Canvas "
               "export.")
    assert err.count(warning) == 2                          # before the grading and after it
    assert err.index(warning) < err.index("ann.ipynb: 0/")


@pytest.mark.integration
def test_grade_writes_a_canvas_import_from_the_file_names(tmp_path, capsys):
    import nbformat
    subs = tmp_path / "download"
    subs.mkdir()
    for name, answer in (("núñezjosé_LATE_4242_99_hw.ipynb", "tau = 0.001"),
                         ("hw-of-someone.ipynb", "tau = 0.001")):
        nbformat.write(nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(answer)]),
                       subs / name)
    status = grade.main([str(subs), "--source", str(SOURCE), "--out", str(tmp_path / "c.csv"),
                         "--format", "canvas", "--roster-from-names", "--column", "HW 1 (55)",
                         "--timeout", "60", "--jobs", "2",
                         *([] if shutil.which("bwrap") else ["--unsafe-no-sandbox"])])
    assert status == 0
    assert read((tmp_path / "c.csv").read_bytes()) == [
        [*lms.CANVAS_COLUMNS, "HW 1 (55)"], ["núñezjosé", "4242", "", "", "", "2"]]
    err = capsys.readouterr().err
    assert ("WARNING: hw-of-someone.ipynb does not match the names of a canvas download "
            "(lastfirst[_LATE]_USERID_ATTACHMENTID_name.ipynb)") in err
    assert "without --column" not in err


def test_the_lms_examples_hold():
    import doctest
    assert doctest.testmod(lms).failed == 0
