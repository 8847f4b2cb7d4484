"""Make the student version and the answer key of an assignment source notebook.

    python3 run.py assign instructor/sources/X.ipynb [--out DIR] [--keys DIR] [--no-verify]

Writes ``student/X.ipynb`` (solutions replaced by ``...  # your answer``,
hidden-check cells gone, outputs and metadata cleared) and
``instructor/keys/X.json`` (questions, answer variables, points and the key
values the models give now).  First it grades, through the real grader, the
source with its solutions (it must score full marks) and the student
version (it must run without errors and score nothing); if either fails,
nothing is written.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import sys
import tempfile
from pathlib import Path

import nbformat

if __package__ in (None, ""):   # run as a script: make ``instructor`` importable
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from instructor.grade import grade_files, instructor_reason
from instructor.sandbox import Limits, SandboxError
from instructor.source import (Assignment, SourceError, load, solution_version,
                               student_version)


def verify(assignment: Assignment, student: nbformat.NotebookNode, folder: Path,
           limits: Limits) -> list[str]:
    """Problems found by grading the solution and the student version; empty if none."""
    folder.mkdir(parents=True, exist_ok=True)
    solution, blank = folder / "solution.ipynb", folder / "student.ipynb"
    nbformat.write(solution_version(assignment), solution)
    nbformat.write(student, blank)
    problems = []
    for row in grade_files(assignment, [solution, blank], limits, jobs=2):
        for name, message in row.messages.items():
            wrong = row.scores[name] < next(q.points for q in assignment.questions
                                            if q.name == name)
            if row.file == solution.name and wrong:
                problems.append(f"the solution of {name} does not get full marks: {message}")
            if row.file == blank.name and row.scores[name] > 0:
                problems.append(f"the student version already scores on {name}: a solution "
                                "is left outside the solution markers")
        if row.status != "ok":
            problems.append(f"the {row.file.removesuffix('.ipynb')} version: {row.status}: "
                            + instructor_reason(dataclasses.replace(
                                row, reason=row.reason.split("; no answer")[0])))
    return problems


def main(argv: list[str] | None = None) -> int:
    """The command line; returns the exit status."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("source", type=Path, help="instructor/sources/NN-name.ipynb")
    parser.add_argument("--out", type=Path, default=Path("student"),
                        help="folder for the student version (default student/)")
    parser.add_argument("--keys", type=Path, default=None,
                        help="folder for the key (default: keys/ beside sources/)")
    parser.add_argument("--timeout", type=float, default=120.0,
                        help="seconds for each verification run (default 120)")
    parser.add_argument("--no-verify", action="store_true",
                        help="skip grading the solution and the student version")
    args = parser.parse_args(argv)
    problems = []
    try:
        assignment = load(args.source)
        student = student_version(assignment)
        if not args.no_verify:
            with tempfile.TemporaryDirectory() as tmp:
                problems = verify(assignment, student, Path(tmp), Limits(timeout=args.timeout))
    except (SourceError, SandboxError) as exc:
        print(f"assign: {args.source}: {exc}", file=sys.stderr)
        return 2
    if problems:
        print(f"{args.source}: not written, because\n- " + "\n- ".join(problems),
              file=sys.stderr)
        return 1
    keys = args.keys or args.source.resolve().parents[1] / "keys"
    args.out.mkdir(parents=True, exist_ok=True)
    keys.mkdir(mode=0o700, parents=True, exist_ok=True)
    nbformat.write(student, args.out / args.source.name)
    key = keys / f"{args.source.stem}.json"
    fd = os.open(key, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
    os.fchmod(fd, 0o600)   # for the instructor's eyes only, even if it existed before
    with open(fd, "w", encoding="utf-8") as f:
        json.dump(assignment.key(), f, indent=1, ensure_ascii=False)
    print(f"wrote {args.out / args.source.name} ({len(assignment.questions)} answers, "
          f"{assignment.max_points:g} points) and {key}"
          + ("" if args.no_verify else "; the solution scores full marks"), file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
