"""Grades in the forms learning-management systems import: Canvas, Moodle, Gradescope.

A roster is a CSV with a ``file`` column, the submission's path in the
submissions folder exactly as ``grade`` reports it, and the columns the LMS
knows the student by (Canvas: ``Student``, ``ID``, ``SIS User ID``, ``SIS Login
ID``, ``Section``, as in its gradebook export; Moodle: any identifier such as
``Email address`` or ``ID number``).  Each output keeps those columns and adds
one with the points; students with no submission get an empty grade (the LMS
leaves it as it is), submissions not in the roster are reported, never guessed.
"""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

CANVAS_COLUMNS = ("Student", "ID", "SIS User ID", "SIS Login ID", "Section")
CANVAS_IDS = ("ID", "SIS User ID", "SIS Login ID")   # Canvas needs one of these to match


class RosterError(ValueError):
    """A roster that cannot be used: no ``file`` column, a file listed twice, ..."""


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


def _join(rows, roster: list[dict]) -> tuple[dict, list[str]]:
    """Total per roster file, and the graded files the roster does not list."""
    totals = {row.file: row.total for row in rows}
    listed = {r["file"] for r in roster}
    return totals, [f for f in totals if f not in listed]


def _csv(header: list[str], lines: list[list[str]]) -> bytes:
    text = io.StringIO(newline="")
    writer = csv.writer(text)
    writer.writerow(header)
    writer.writerows(lines)
    return text.getvalue().encode("utf-8", "surrogateescape")


def canvas(rows, roster: list[dict], column: str) -> tuple[bytes, list[str]]:
    """Canvas's gradebook import CSV, and the graded files missing from the roster.

    The header is Canvas's (``Student, ID, SIS User ID, SIS Login ID, Section``,
    those the roster has) and ``column``, the assignment as Canvas names it
    (e.g. ``"Modeling 1 (1234)"``, as in its gradebook export).
    """
    totals, unlisted = _join(rows, roster)
    kept = [c for c in CANVAS_COLUMNS if c in roster[0]] if roster else list(CANVAS_COLUMNS)
    lines = []
    for r in roster:
        total = totals.get(r["file"])
        lines.append([r[c] for c in kept] + ["" if total is None else f"{total:g}"])
    return _csv([*kept, column], lines), unlisted


def moodle(rows, roster: list[dict], column: str) -> tuple[bytes, list[str]]:
    """A CSV for Moodle's grade import: the roster's columns but ``file``, and ``column``.

    In Moodle (Grades > Import > CSV file) map an identifier column (``Email
    address``, ``ID number``) to the user and ``column`` to the assignment.
    """
    totals, unlisted = _join(rows, roster)
    kept = [c for c in roster[0] if c != "file"] if roster else []
    lines = []
    for r in roster:
        total = totals.get(r["file"])
        lines.append([r[c] for c in kept] + ["" if total is None else f"{total:g}"])
    return _csv([*kept, column], lines), unlisted


def gradescope(row, questions) -> bytes:
    """Gradescope's ``results.json`` for one submission: the score and one test per question.

    Parameters
    ----------
    row : grade.Row
        The submission's grade.
    questions : sequence of source.Question
        The assignment's questions, for their points.
    """
    tests = []
    for q in questions:
        got = row.scores.get(q.name, 0.0)
        tests.append({"name": q.name, "score": got, "max_score": q.points,
                      "status": "passed" if got >= q.points else "failed",
                      "output": row.messages.get(q.name, "no answer")})
    output = f"{row.total:g} of {row.max_points:g} points; the notebook ran: {row.status}"
    results = {"score": row.total, "output": output + (f" ({row.reason})" if row.reason else ""),
               "visibility": "visible", "tests": tests}
    return (json.dumps(results, indent=1, ensure_ascii=True) + "\n").encode()
