"""Grades in the forms learning-management systems import: Canvas, Moodle, Gradescope.

A roster is a CSV with a ``file`` column, the submission's path in the
submissions folder exactly as ``grade`` reports it, and the columns the LMS
knows the student by (Canvas: ``Student``, ``ID``, ``SIS User ID``, ``SIS Login
ID``, ``Section``, as in its gradebook export; Moodle: any identifier such as
``Email address`` or ``ID number``).  Each output keeps those columns and adds
one with the points (raw points, not scaled to the LMS assignment's maximum).
Students with no submission are left out of the file, so that the import leaves
their grade as it is (an empty cell would erase it: Moodle's CSV import sets an
empty grade to none), and are reported; so are submissions not in the roster,
never guessed.
Without a roster, :func:`roster_from_names` reads the students' ids from the file
names of Canvas's and Moodle's submission downloads.
"""

from __future__ import annotations

import csv
import dataclasses
import datetime
import io
import json
import re
from pathlib import Path

# Canvas's gradebook importer reads the header by position (instructure/canvas-lms,
# lib/gradebook_importer.rb: row_has_student_headers? wants "Student" in the first column
# and "ID" in the second, update_column_count takes "SIS User ID" and "SIS Login ID" from
# the third and fourth, and header? refuses the file unless the last student column, before
# the assignments, is "Section"; process_student reads the Canvas user id from row[1]).
# So all five are always written, in this order, blank where the roster has none.
CANVAS_COLUMNS = ("Student", "ID", "SIS User ID", "SIS Login ID", "Section")
CANVAS_IDS = ("ID", "SIS User ID", "SIS Login ID")   # Canvas needs one of these to match


class RosterError(ValueError):
    """A roster that cannot be used: no ``file`` column, a file listed twice, ..."""


@dataclasses.dataclass(frozen=True)
class NamePattern:
    """How an LMS names the files of its submissions download.

    Parameters
    ----------
    shape : str
        The pattern as an instructor reads it, for messages [-].
    regex : re.Pattern
        Matches a whole submission path; its groups ``name`` and ``id`` are the
        student's name and id as the LMS wrote them [-].
    """

    shape: str
    regex: re.Pattern


NAME_PATTERNS = {
    # Canvas's own rule (lib/content_zipper.rb): the sortable name lower-cased, every
    # character but letters, digits and _ dropped and any _digits_ in it joined (so the
    # first _digits_ is the user id, as Canvas reads it back), _LATE for a late
    # submission, the user id, the file's attachment id, the file's name.  Anonymous
    # grading writes anon_ and no user id: not matched.
    "canvas": NamePattern("lastfirst[_LATE]_USERID_ATTACHMENTID_name.ipynb",
                          re.compile(r"(?:.*/)?(?!anon_)(?P<name>[^/]+?)(?P<late>_LATE)?"
                                     r"_(?P<id>\d+)_\d+_[^/]+")),
    # Moodle's (mod/assign, "download submissions in folders"): the full name with its
    # _ made spaces, the participant number of this assignment, the plugin, a folder
    "moodle": NamePattern("Full Name_PARTICIPANT_assignsubmission_file_/name.ipynb",
                          re.compile(r"(?:.*/)?(?P<name>[^/_]+)_(?P<id>\d+)"
                                     r"_assignsubmission_file_/.+")),
}
MOODLE_WORKSHEET = ("Identifier", "Full name", "Last modified (grade)")
MOODLE_GRADE = "Grade"    # the grading worksheet's grade column (Moodle in English)


def read_roster(path: Path, need: tuple[str, ...] = ()) -> list[dict]:
    """The roster's rows, each a dict of column -> text, in file order.

    Parameters
    ----------
    path : pathlib.Path
        The roster CSV (UTF-8, a byte-order mark allowed, as spreadsheets write it).
    need : tuple of str, optional
        Columns of which at least one must be there [-].

    Raises
    ------
    RosterError
        If there is no ``file`` column, none of ``need``, or a file appears twice.
    """
    with open(path, newline="", encoding="utf-8-sig") as f:
        reader = csv.DictReader(f)
        columns = reader.fieldnames or []
        rows = list(reader)
    if "file" not in columns:
        raise RosterError(f"{path}: no 'file' column (the submission's path in the "
                          f"submissions folder); columns are {', '.join(columns) or 'none'}")
    if need and not set(need) & set(columns):
        raise RosterError(f"{path}: needs one of the columns {', '.join(need)}")
    seen = set()
    for number, row in enumerate(rows, start=2):
        if row["file"] in seen and row["file"]:
            raise RosterError(f"{path}, line {number}: {row['file']!r} is listed twice")
        seen.add(row["file"])
    return rows


def roster_from_names(files: list[str], lms: str,
                      modified: str | None = None) -> tuple[list[dict], list[str]]:
    """A roster made from the submissions' paths as the LMS named them, and those that do not match.

    Parameters
    ----------
    files : list of str
        Submission paths in the submissions folder, as ``grade`` reports them [-].
    lms : str
        ``"canvas"`` or ``"moodle"``: whose :data:`NAME_PATTERNS` to read [-].
    modified : str, optional
        Moodle's ``Last modified (grade)`` [-]; default now, in ISO 8601.

    Returns
    -------
    roster : list of dict
        One row per matching path, in the order of ``files``: ``file`` and, for
        Canvas, ``Student`` (the name as the file name has it), ``ID`` (the Canvas
        user id), and ``SIS User ID``, ``SIS Login ID``, ``Section`` empty; for
        Moodle's grading worksheet, ``Identifier`` (``Participant 12345``),
        ``Full name`` and ``Last modified (grade)`` [-].
    unmatched : list of str
        The paths that do not match, never guessed [-].

    Raises
    ------
    RosterError
        If ``lms`` is neither, or one student id has more than one submission
        (every such student and file named).

    Examples
    --------
    >>> roster, unmatched = roster_from_names(
    ...     ["smithbob_LATE_4242_99_hw.ipynb", "notes.ipynb"], "canvas")
    >>> roster[0]["Student"], roster[0]["ID"], unmatched
    ('smithbob', '4242', ['notes.ipynb'])
    """
    if lms not in NAME_PATTERNS:
        raise RosterError(f"lms must be one of {', '.join(NAME_PATTERNS)}, got {lms!r}")
    modified = modified or datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds")
    roster, unmatched, by_id = [], [], {}
    for file in files:
        match = NAME_PATTERNS[lms].regex.fullmatch(file)
        if match is None:
            unmatched.append(file)
            continue
        name, number = match["name"], match["id"]
        by_id.setdefault(number, []).append(file)
        if lms == "canvas":
            roster.append({"file": file, "Student": name, "ID": number, "SIS User ID": "",
                           "SIS Login ID": "", "Section": ""})
        else:
            roster.append({"file": file, "Identifier": f"Participant {number}",
                           "Full name": name, "Last modified (grade)": modified})
    twice = [f"id {number}: {', '.join(paths)}" for number, paths in by_id.items()
             if len(paths) > 1]
    if twice:
        raise RosterError("more than one submission for one student (keep one notebook "
                          "per student in the folder and grade again): " + "; ".join(twice))
    return roster, unmatched


def _join(rows, roster: list[dict]) -> tuple[list[tuple[dict, float]], list[str], list[str]]:
    """The roster rows that have a graded submission with its total, the graded files
    the roster does not list, and the students of the roster without a submission."""
    totals = {row.file: row.total for row in rows}
    listed = {r["file"] for r in roster}
    graded = [(r, totals[r["file"]]) for r in roster if r["file"] in totals]
    absent = [who(r) for r in roster if r["file"] not in totals]
    return graded, [f for f in totals if f not in listed], absent


def who(student: dict) -> str:
    """A roster row as a warning names the student: its columns but ``file``, and the file.

    Examples
    --------
    >>> who({"Student": "Lee, Ann", "ID": "7", "Section": "", "file": "lee.ipynb"})
    'Lee, Ann / 7 (file lee.ipynb)'
    >>> who({"Email address": "b@x", "file": ""})
    'b@x (no file)'
    """
    named = " / ".join(v for k, v in student.items() if k != "file" and v) or "a student"
    return named + (f" (file {student['file']})" if student.get("file") else " (no file)")


def _csv(header: list[str], lines: list[list[str]]) -> bytes:
    text = io.StringIO(newline="")
    writer = csv.writer(text)
    writer.writerow(header)
    writer.writerows(lines)
    return text.getvalue().encode("utf-8", "surrogateescape")


def canvas(rows, roster: list[dict], column: str) -> tuple[bytes, list[str], list[str]]:
    """Canvas's gradebook import CSV, the graded files missing from the roster, and the
    students of the roster without a submission (left out of the CSV).

    The header is always Canvas's five student columns in its order (``Student, ID,
    SIS User ID, SIS Login ID, Section``: Canvas reads them by position; those the
    roster lacks are blank) and ``column``, the assignment as Canvas names it in its
    gradebook export (e.g. ``"Modeling 1 (1234)"``, the title and the assignment id).
    """
    graded, unlisted, absent = _join(rows, roster)
    lines = [[r.get(c, "") for c in CANVAS_COLUMNS] + [f"{total:g}"] for r, total in graded]
    return _csv([*CANVAS_COLUMNS, column], lines), unlisted, absent


def moodle(rows, roster: list[dict], column: str) -> tuple[bytes, list[str], list[str]]:
    """A CSV for Moodle's grade import (the roster's columns but ``file``, and ``column``),
    the graded files missing from the roster, and the students of the roster without a
    submission (left out of the CSV: Moodle's CSV import, grade/import/csv/classes/
    load_data.php, makes an empty or ``-`` cell a grade of null, erasing the grade).

    In Moodle (Grades > Import > CSV file) map an identifier column (``Email
    address``, ``ID number``) to the user and ``column`` to the assignment.
    """
    graded, unlisted, absent = _join(rows, roster)
    kept = [c for c in roster[0] if c != "file"] if roster else []
    lines = [[r[c] for c in kept] + [f"{total:g}"] for r, total in graded]
    return _csv([*kept, column], lines), unlisted, absent


def gradescope(row, questions, output: str | None = None) -> bytes:
    """Gradescope's ``results.json`` for one submission: the score and one test per question.

    The format of Gradescope's autograder specifications: ``score``, ``output``,
    ``visibility`` and ``stdout_visibility`` (``hidden``: the grader's log is for
    the instructor), and ``tests``, each with ``name``, ``score``, ``max_score``,
    ``status``, ``output`` (the check's message) and ``visibility``.

    Parameters
    ----------
    row : grade.Row
        The submission's grade.
    questions : sequence of source.Question
        The assignment's questions, for their names and points.
    output : str, optional
        The text on the whole submission [-]; default the points and how the
        notebook ran.
    """
    tests = []
    for q in questions:
        got = row.scores.get(q.name, 0.0)
        tests.append({"name": q.name, "score": got, "max_score": q.points,
                      "status": "passed" if got >= q.points else "failed",
                      "output": row.messages.get(q.name, "no answer"), "visibility": "visible"})
    if output is None:
        output = f"{row.total:g} of {row.max_points:g} points; the notebook ran: {row.status}" \
            + (f" ({row.reason})" if row.reason else "")
    results = {"score": row.total, "output": output, "visibility": "visible",
               "stdout_visibility": "hidden", "tests": tests}
    return (json.dumps(results, indent=1, ensure_ascii=True) + "\n").encode()
