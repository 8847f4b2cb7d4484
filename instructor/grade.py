"""Grade a folder of submitted notebooks against an assignment source; write one CSV row each.

    python3 run.py grade SUBMISSIONS_DIR --source instructor/sources/X.ipynb --out grades.csv
                         [--feedback DIR] [--timeout 60] [--cell-timeout S] [--memory 1GB]
                         [--check-timeout 10] [--jobs N] [--unsafe-no-sandbox]
                         [--format csv|canvas|moodle|gradescope] [--roster R.csv] [--column C]
                         [--roster-from-names]

Every ``*.ipynb`` (any case) in the folder and its subfolders (one folder
per student, as an LMS downloads them) is run in a bubblewrap sandbox of its
own (see ``sandbox.py``), several at once; the answers it defined are then
checked by the source's hidden checks in a process of their own, under a
time and memory limit (see ``checks.py``).  Each file gets a row (file,
total, max, one column per answer, status, reason), even one that loops,
runs out of memory, kills its kernel or is not a notebook; with
``--feedback`` each also gets a Markdown file for the student.
"""

from __future__ import annotations

import argparse
import concurrent.futures
import contextlib
import csv
import dataclasses
import html
import io
import os
import re
import stat
import sys
import tempfile
import time
from pathlib import Path

if __package__ in (None, ""):   # run as a script: make ``instructor`` importable
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from instructor import lms
from instructor.checks import CHECK_SECONDS, Checker
from instructor.sandbox import (Limits, Run, Sandbox, SandboxError, parse_memory,
                                readable_by_others)
from instructor.source import Assignment, SourceError, load

STATUSES = ("ok", "error", "timeout", "died", "invalid", "crashed")
SKIPPED_FOLDERS = {".ipynb_checkpoints"}   # Jupyter's autosaves, not submissions


@dataclasses.dataclass
class Row:
    """The grade of one submission.

    Parameters
    ----------
    file : str
        The submission's file name [-].
    scores : dict of str to float
        Points per answer variable [points].
    max_points : float
        Points possible [points].
    status : str
        One of :data:`STATUSES` [-].
    reason : str
        What went wrong, if anything: failing cells, missing answers [-]; shown
        to the student (feedback, Gradescope).
    messages : dict of str to str
        The checks' feedback per answer [-].
    seconds : float
        Wall-clock time of its run [s].
    detail : str
        For the instructor only (the CSV and the log): the end of the runner's
        error output of a ``crashed`` run [-].
    """

    file: str
    scores: dict
    max_points: float
    status: str
    reason: str
    messages: dict
    seconds: float = 0.0
    detail: str = ""

    @property
    def total(self) -> float:
        """Points earned [points]."""
        return sum(self.scores.values())


class Unsupported:
    """An answer of a type the runner could not send (a function, a widget, ...)."""

    def __init__(self, kind: str):
        self.kind = kind


def decode(value, depth: int = 0):
    """A JSON answer from the runner as the value handed to a check.

    Numbers, strings (pint quantities arrive as ``"magnitude unit"``, sympy
    objects as their ``str()``), truth values and lists pass through;
    ``{"complex": [re, im]}`` and ``{"float": "nan"}`` are rebuilt; anything
    else becomes :class:`Unsupported`.

    Examples
    --------
    >>> decode({"complex": [-1.0, 2.0]}), decode([1, "2 s"]), decode({"float": "inf"})
    ((-1+2j), [1, '2 s'], inf)
    """
    if value is None or isinstance(value, (bool, int, float)):
        return value
    if isinstance(value, str):
        return value[:10000]
    if isinstance(value, list) and depth < 3:
        return [decode(v, depth + 1) for v in value[:1000]]
    if isinstance(value, dict):
        parts = value.get("complex")
        if isinstance(parts, list) and len(parts) == 2 \
                and all(isinstance(p, (int, float)) for p in parts):
            return complex(*parts)
        if value.get("float") in ("nan", "inf", "-inf"):
            return float(value["float"])
        return Unsupported(str(value.get("unsupported", "object"))[:100])
    return Unsupported(type(value).__name__)


def score(assignment: Assignment, file: str, run: Run, limits: Limits,
          checker: Checker) -> Row:
    """Check the answers of one run with the hidden checks and say what happened to it.

    The checks run in ``checker``'s process, never here: an answer on which
    one takes too long or too much memory gets 0 points and a message saying so.
    """
    scores, messages, missing = {}, {}, []
    for q in assignment.questions:
        scores[q.name] = 0.0
        if q.name not in run.answers:
            missing.append(q.name)
            messages[q.name] = "no answer"
            continue
        answer = decode(run.answers[q.name])
        if isinstance(answer, Unsupported):
            messages[q.name] = f"an answer of type {answer.kind} cannot be graded"
            continue
        fraction, messages[q.name] = checker.check(q.name, run.answers[q.name])
        scores[q.name] = q.points * fraction if fraction is not None else 0.0
    status, problems = _outcome(run, limits)
    if missing and status != "invalid":
        problems.append("no answer: " + ", ".join(missing))
    return Row(file, scores, assignment.max_points, status, "; ".join(problems), messages,
               run.seconds, _detail(run) if status == "crashed" else "")


def _detail(run: Run) -> str:
    """The end of the runner's error output (or its exit status), for the instructor only.

    It can name the grader's paths (a traceback, bubblewrap's own errors, an
    exception of the grader), so it never goes to a student: not into the
    feedback, nor into Gradescope's results.
    """
    tail = run.stderr.strip().splitlines()[-1:] or [f"exit status {run.returncode}"]
    return tail[0][:300]


def _outcome(run: Run, limits: Limits) -> tuple[str, list[str]]:
    """Status and the problems worth reporting, from the runner's events.

    The events passed :func:`sandbox.valid_record`; what is read here is still
    checked for its type, so a record made up by a submission cannot break it.
    """
    events = [e for e in run.events if isinstance(e, dict)]

    def number(e) -> str:
        index = e.get("index")
        return str(index + 1) if isinstance(index, int) and not isinstance(index, bool) else "?"

    kinds = {e.get("event"): e for e in events if isinstance(e.get("event"), str)}
    cells = [e for e in events if e.get("event") == "cell"]
    last = f"cell {number(cells[-1])}" if cells else "kernel start"
    errors = [f"cell {number(e)}: {str(e.get('ename'))[:100]}"
              + (f": {str(e.get('evalue'))[:300]}" if e.get("evalue") else "")
              for e in events if e.get("event") == "error"]
    if len(errors) > 3:
        errors = [*errors[:3], f"and {len(errors) - 3} more failing cells"]
    if "invalid" in kinds:
        return "invalid", [str(kinds["invalid"].get("reason", "not a notebook"))[:300]]
    if run.timed_out:
        return "timeout", [f"time limit of {limits.timeout:g} s reached in {last}", *errors]
    if "died" in kinds:
        return "died", [f"the kernel died in {last} (os._exit, a signal or a crash); "
                        "scored on the answers before it", *errors]
    if "stuck" in kinds:
        return "timeout", [f"{last} ran past {limits.per_cell} s and ignored the interrupt; "
                           "scored on the answers before it", *errors]
    if "done" not in kinds:   # what the runner printed is in Row.detail, for the instructor
        return "crashed", [f"the run stopped in {last} (the grader could not finish running "
                           "the notebook); scored on the answers before it", *errors]
    return ("error" if errors else "ok"), errors


FORMULA_START = ("=", "+", "-", "@", "\t", "\r")


def _cell(value) -> str:
    """A display field (the reason) on one line, that a spreadsheet will not read as a formula."""
    text = " ".join(str(value).split())
    return "'" + text if text.startswith(FORMULA_START) else text


# ---------------------------------------------------------------- files out


def folder_problem(folder: Path) -> str | None:
    """Why the grader should not write into ``folder``, or None.

    A folder that others may write to is refused unless it is sticky (as
    ``/tmp``) and owned by root or the grader: there another user could
    rename or replace the grader's files before they are complete.
    """
    try:
        info = os.stat(folder)
    except FileNotFoundError:
        return f"{folder} does not exist"
    except OSError as exc:
        return f"cannot use {folder} ({exc.strerror})"
    if not stat.S_ISDIR(info.st_mode):
        return f"{folder} is not a folder"
    if info.st_mode & 0o022 and not (info.st_mode & stat.S_ISVTX
                                     and info.st_uid in (0, os.geteuid())):
        return (f"{folder} can be written by other users and is not sticky: one of them "
                "could replace the file written there; use a folder only you can write")
    return None


def write_private(path: Path, data: bytes, mode: int = 0o600) -> None:
    """Write ``data`` to ``path`` at once: a new temporary file beside it, then a rename.

    The temporary file is made by :func:`tempfile.mkstemp` (O_CREAT | O_EXCL |
    O_NOFOLLOW, a random name), so nothing planted in the folder, a symlink
    included, is ever written through; the rename replaces a link at ``path``
    itself, never its target.
    """
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".part")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fchmod(f.fileno(), mode)
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def write_csv(rows: list[Row], names: list[str], out: Path) -> None:
    """One row per submission: file, total, max, a column per answer, status, reason.

    ``file`` is the submission's path in the submissions folder exactly as it
    is (the key to join with a roster; the csv module quotes what needs it, and
    a name that is not UTF-8 is written as its bytes); only ``reason`` is made
    safe for a spreadsheet by :func:`_cell`.
    """
    text = io.StringIO(newline="")
    writer = csv.writer(text)
    writer.writerow(["file", "total", "max", *names, "status", "reason"])
    for row in rows:
        writer.writerow([row.file, f"{row.total:g}", f"{row.max_points:g}",
                         *(f"{row.scores[n]:g}" for n in names), row.status,
                         _cell(instructor_reason(row))])
    write_private(out, text.getvalue().encode("utf-8", "surrogateescape"))


def instructor_reason(row: Row) -> str:
    """The reason as the instructor reads it: with the runner's last words of a crash."""
    if not row.detail:
        return row.reason
    return "; ".join(filter(None, [row.reason, f"the runner's error output ends: {row.detail}"]))


def _markdown(text) -> str:
    """``text`` shown as it is in Markdown: no HTML, links, emphasis or code from it."""
    text = html.escape(" ".join(str(text).split()), quote=False)
    return re.sub(r"([\\`*_\[\]{}|#~!])", r"\\\1", text)


def feedback_name(file: str, taken: set[str]) -> str:
    """A file name for the feedback on ``file``: its letters kept, never one in ``taken``.

    Examples
    --------
    >>> feedback_name("alice.ipynb", set()), feedback_name("alice.ipynb", {"alice.md"})
    ('alice.md', 'alice-2.md')
    >>> feedback_name("../x/=bob.ipynb", set())[:10]
    'x_bob-271d'
    """
    stem = file[:-len(".ipynb")] if file.endswith(".ipynb") else file
    safe = re.sub(r"[^A-Za-z0-9._-]+", "_", stem).strip("._-")[:100] or "submission"
    if safe != stem:   # changed: a short hash of the exact name keeps two names apart
        digest = __import__("hashlib").sha256(file.encode("utf-8", "surrogateescape"))
        safe += "-" + digest.hexdigest()[:8]
    name, n = f"{safe}.md", 1
    while name in taken:
        n += 1
        name = f"{safe}-{n}.md"
    taken.add(name)
    return name


def feedback(row: Row, assignment: Assignment) -> str:
    """The Markdown a student gets: every question, right or wrong, the checks' message, points."""
    lines = [f"# Feedback on {_markdown(row.file)}", "",
             f"**{row.total:g} of {row.max_points:g} points.**", ""]
    if row.status != "ok" or row.reason:
        lines += [f"How the notebook ran: {row.status}. {_markdown(row.reason)}".rstrip(), ""]
    for number, q in enumerate(assignment.questions, start=1):
        got = row.scores.get(q.name, 0.0)
        verdict = "right" if got >= q.points else "wrong" if got <= 0 else "partly right"
        prompt = next((line.lstrip("#").strip() for line in q.prompt.splitlines()
                       if line.strip()), "")
        lines += [f"## {number}. `{q.name}`: {verdict}, {got:g} of {q.points:g} points", ""]
        if prompt:
            lines += [f"> {_markdown(prompt[:300])}", ""]
        lines += [_markdown(row.messages.get(q.name, "no answer")), ""]
    return "\n".join(lines)


def write_feedback(rows: list[Row], assignment: Assignment, folder: Path) -> dict[str, str]:
    """One Markdown file per row in ``folder``; submission -> feedback file name."""
    taken, names = set(), {}
    for row in rows:
        names[row.file] = feedback_name(row.file, taken)
        write_private(Path(folder) / names[row.file],
                      feedback(row, assignment).encode("utf-8", "surrogateescape"))
    return names


# ---------------------------------------------------------------- grading


def warn_if_exposed(paths, advice: str) -> None:
    """Warn about each of ``paths`` that any user of the machine can read."""
    for path in paths:
        if readable_by_others(path):
            print(f"WARNING: {path} is readable by other users, so a submission run without "
                  f"bubblewrap can read it: {advice}", file=sys.stderr)


def find_submissions(folder: Path) -> list[Path]:
    """Every ``*.ipynb``, in any case, in ``folder`` and its subfolders, sorted by path.

    Symlinks are not followed into folders (a symlink named ``*.ipynb`` is
    listed, and refused when it is opened); Jupyter's ``.ipynb_checkpoints``
    are skipped.  A folder named ``*.ipynb`` is listed too, so that it gets a
    row saying what it is, and searched.
    """
    found = []
    def unreadable(exc: OSError) -> None:
        print(f"WARNING: cannot search {exc.filename} ({exc.strerror}); its notebooks get "
              "no row", file=sys.stderr)

    for top, dirs, files in os.walk(folder, followlinks=False, onerror=unreadable):
        dirs[:] = sorted(d for d in dirs if d not in SKIPPED_FOLDERS)
        found += [Path(top, n) for n in dirs + files if n.lower().endswith(".ipynb")]
    return sorted(found, key=lambda p: p.relative_to(folder).as_posix())


def grade_files(assignment: Assignment, files: list[Path], limits: Limits, jobs: int,
                sandbox: Sandbox | None = None, progress=None, root: Path | None = None,
                check_seconds: float = CHECK_SECONDS) -> list[Row]:
    """Grade ``files``, ``jobs`` at a time; rows in the order of ``files``.

    Parameters
    ----------
    assignment : Assignment
        The source: answer variables, points and hidden checks.
    files : list of pathlib.Path
        The submitted notebooks.
    limits : Limits
        Time and memory per submission.
    jobs : int
        Submissions run at once [-], >= 1.
    sandbox : Sandbox, optional
        One to reuse; by default a new one for this call.
    progress : callable, optional
        Called with each :class:`Row` as it is graded.
    root : pathlib.Path, optional
        The submissions folder: a row's ``file`` is the path in it (default: the file name).
    check_seconds : float, optional
        Time one hidden check may take on one answer [s], > 0.
    """
    own = sandbox is None
    sandbox = sandbox or Sandbox(jobs)
    checker = Checker(assignment.path, check_seconds).start()   # loads while the runs start
    try:
        rows = {}
        with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
            futures = {pool.submit(sandbox.run, f, assignment.names, limits): f for f in files}
            for future in concurrent.futures.as_completed(futures):
                f = futures[future]
                try:
                    run = future.result()
                except Exception as exc:   # the grader's own failure for this file only
                    run = Run({}, [], stderr=f"{type(exc).__name__}: {exc}")
                rows[f] = score(assignment, relative(f, root), run, limits, checker)
                if progress:
                    progress(rows[f])
        return [rows[f] for f in files]
    finally:
        checker.close()
        if own:
            sandbox.close()


def relative(file: Path, root: Path | None) -> str:
    """The name a submission's row gets: its path in ``root``, or its file name."""
    return file.relative_to(root).as_posix() if root else file.name


def positive_seconds(text: str) -> float:
    """A time limit given on the command line [s], > 0."""
    value = float(text)
    if not value > 0:   # not NaN either
        raise argparse.ArgumentTypeError(f"must be > 0 [s], got {text}")
    return value


def add_limit_options(parser: argparse.ArgumentParser) -> None:
    """``--timeout``, ``--cell-timeout``, ``--memory`` and ``--check-timeout``, as ``grade``
    takes them (and the Gradescope autograder, which passes them on to it)."""
    parser.add_argument("--timeout", type=positive_seconds, default=60.0,
                        help="seconds per submission, kernel start included (default 60)")
    parser.add_argument("--cell-timeout", type=positive_seconds, default=None,
                        help="seconds per cell before an interrupt (default: timeout/2)")
    parser.add_argument("--memory", type=parse_memory, default=2**30,
                        help="memory per process, e.g. 1GB (default)")
    parser.add_argument("--check-timeout", type=positive_seconds, default=CHECK_SECONDS,
                        help=f"seconds one hidden check may take on one answer "
                             f"(default {CHECK_SECONDS:g})")


def canvas_column_warning(column: str) -> str:
    """What ``--format canvas`` without ``--column`` risks: a new assignment in Canvas."""
    return (f"WARNING: --format canvas without --column: the grades go in a column named "
            f"{column!r} (the source's name). Canvas matches an assignment by its column "
            "header exactly as in Canvas's gradebook export, the title and the assignment id "
            "in parentheses, e.g. \"HW 1 (12345)\"; any other header makes Canvas create a "
            "new assignment. Pass --column with the header of your Canvas export.")


def _report(row: Row) -> None:
    reason = instructor_reason(row)
    print(f"{row.file}: {row.total:g}/{row.max_points:g} {row.status} ({row.seconds:.1f} s)"
          + (f" {reason}" if reason else ""), file=sys.stderr)


def main(argv: list[str] | None = None) -> int:
    """The command line; returns the exit status."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("submissions", type=Path,
                        help="folder of submitted .ipynb files (subfolders searched too)")
    parser.add_argument("--source", type=Path, required=True, help="the assignment source")
    parser.add_argument("--out", type=Path, default=Path("grades.csv"),
                        help="the CSV to write, in an existing folder (default grades.csv)")
    parser.add_argument("--feedback", type=Path, default=None,
                        help="folder for one Markdown feedback file per submission "
                             "(created if missing)")
    add_limit_options(parser)
    parser.add_argument("--format", choices=("csv", "canvas", "moodle", "gradescope"),
                        default="csv", help="csv (default, all columns); canvas or moodle "
                        "(a grade-import CSV, needs --roster or --roster-from-names); "
                        "gradescope (results.json of one submission)")
    parser.add_argument("--roster", type=Path, default=None,
                        help="CSV with a 'file' column (the submission's path in the folder) "
                             "and the students' LMS columns")
    parser.add_argument("--column", default=None,
                        help="the assignment's column in the LMS (default: the source's name); "
                             "for Canvas its header exactly as in Canvas's gradebook export, "
                             "e.g. 'HW 1 (12345)'")
    parser.add_argument("--roster-from-names", action="store_true",
                        help="no roster: read the students' ids from the file names of a "
                             "Canvas or Moodle submissions download")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--unsafe-no-sandbox", action="store_true",
                        help="run submissions without bubblewrap if it is missing: they can "
                             "then read what the grading user can and use the network")
    args = parser.parse_args(argv)
    if not args.submissions.is_dir():
        parser.error(f"{args.submissions} is not a folder")
    problems = [folder_problem(args.out.parent)]
    if args.out.is_dir():
        problems.append(f"--out {args.out} is a folder; give a file name")
    if args.feedback is not None:
        if not args.feedback.exists() and not args.feedback.is_symlink():
            args.feedback.mkdir(mode=0o700, parents=True)
        problems.append(folder_problem(args.feedback))
    roster = None
    if args.format in ("canvas", "moodle"):
        if args.roster is None and not args.roster_from_names:
            problems.append(f"--format {args.format} needs --roster or --roster-from-names")
        elif args.roster is not None and args.roster_from_names:
            problems.append("--roster and --roster-from-names exclude each other; give one")
        elif args.roster_from_names and args.format == "moodle" and args.column:
            problems.append(f"--column is not for --format moodle --roster-from-names: "
                            f"Moodle's grading worksheet calls it {lms.MOODLE_GRADE!r}")
        elif args.roster is not None:
            try:
                roster = lms.read_roster(args.roster, lms.CANVAS_IDS
                                         if args.format == "canvas" else ())
            except OSError as exc:
                problems.append(f"cannot read the roster {args.roster} ({exc.strerror})")
            except (lms.RosterError, UnicodeDecodeError) as exc:
                problems.append(str(exc))
    elif args.roster is not None or args.roster_from_names:
        problems.append(f"{'--roster' if args.roster else '--roster-from-names'} is for "
                        "--format canvas or moodle")
    problems = [p for p in problems if p]
    files = find_submissions(args.submissions) if not problems else []
    if args.roster_from_names and files:
        try:
            roster, _ = lms.roster_from_names([relative(f, args.submissions) for f in files],
                                              args.format)
        except lms.RosterError as exc:
            problems.append(str(exc))
    if args.format == "gradescope" and len(files) > 1:
        problems.append(f"--format gradescope grades one submission, found {len(files)}")
    if problems:   # before any grading, not after an hour of it
        print("\n".join(f"grade: {p}" for p in problems), file=sys.stderr)
        return 2
    if not files:
        print(f"grade: no *.ipynb in {args.submissions} or its subfolders", file=sys.stderr)
        return 1
    limits = Limits(args.timeout, args.memory, args.cell_timeout)
    try:
        sandbox = Sandbox(args.jobs, use_bwrap=None if args.unsafe_no_sandbox else True)
    except SandboxError as exc:
        print(f"grade: {exc}", file=sys.stderr)
        return 2
    try:
        assignment = load(args.source)
    except SourceError as exc:
        sandbox.close()
        print(f"grade: {exc}", file=sys.stderr)
        return 2
    if args.format == "canvas" and not args.column:   # said before the grading, and after
        print(canvas_column_warning(assignment.path.stem), file=sys.stderr)
    start = time.monotonic()
    with sandbox:
        print(sandbox.describe(), file=sys.stderr)
        if not sandbox.bwrap:
            print("WARNING: --unsafe-no-sandbox and no working bubblewrap: submissions can "
                  "use the network and read every file the grading user can", file=sys.stderr)
            key = args.source.resolve().parents[1] / "keys" / f"{args.source.stem}.json"
            warn_if_exposed([args.source, key], "chmod 700 the instructor/ folder")
            warn_if_exposed([args.submissions], "chmod 700 the submissions folder, or one "
                            "submission can copy another's answers")
        rows = grade_files(assignment, files, limits, args.jobs, sandbox, progress=_report,
                           root=args.submissions, check_seconds=args.check_timeout)
    column = args.column or assignment.path.stem
    if args.roster_from_names and args.format == "moodle":
        column = lms.MOODLE_GRADE
    if args.format == "csv":
        write_csv(rows, assignment.names, args.out)
    elif args.format == "gradescope":
        write_private(args.out, lms.gradescope(rows[0], assignment.questions), 0o644)
    else:
        data, unlisted, absent = (lms.canvas if args.format == "canvas" else lms.moodle)(
            rows, roster, column)
        write_private(args.out, data)
        where = f"is not in the roster {args.roster}" if args.roster else \
            f"does not match the names of a {args.format} download " \
            f"({lms.NAME_PATTERNS[args.format].shape})"
        for file in unlisted:
            print(f"WARNING: {file} {where}; its grade is not in {args.out}", file=sys.stderr)
        for student in absent:   # an empty cell would erase the grade the LMS has
            print(f"WARNING: no submission graded for {student}: left out of {args.out}, "
                  "so the import leaves the grade in the LMS as it is", file=sys.stderr)
        if args.format == "canvas" and not args.column:
            print(canvas_column_warning(column), file=sys.stderr)   # again, after the log
    if args.feedback is not None:
        write_feedback(rows, assignment, args.feedback)
    took = time.monotonic() - start
    print(f"{len(rows)} submissions graded in {took:.1f} s with {args.jobs} jobs "
          f"({took / max(1, len(rows)):.1f} s each); wrote {args.out}"
          + (f" and feedback in {args.feedback}" if args.feedback else ""), file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
