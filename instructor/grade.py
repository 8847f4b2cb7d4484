"""Grade a folder of submitted notebooks against an assignment source; write one CSV row each.

    python3 run.py grade SUBMISSIONS_DIR --source instructor/sources/X.ipynb --out grades.csv
                         [--timeout 60] [--cell-timeout S] [--memory 1GB] [--jobs N]

Every ``*.ipynb`` in the folder is run in a subprocess of its own (see
``sandbox.py``), several at once; the answers it defined are then checked
here, in the grader's process, by the source's hidden checks.  Each file
gets a row (file, total, max, one column per answer, status, reason), even
one that loops, runs out of memory, kills its kernel or is not a notebook.
"""

from __future__ import annotations

import argparse
import concurrent.futures
import contextlib
import csv
import dataclasses
import os
import signal
import sys
import threading
import time
from pathlib import Path

if __package__ in (None, ""):   # run as a script: make ``instructor`` importable
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from instructor.sandbox import (Limits, Run, Sandbox, SandboxError, parse_memory,
                                readable_by_others)
from instructor.source import Assignment, SourceError, load

CHECK_SECONDS = 10   # longest one hidden check may take on one answer
STATUSES = ("ok", "error", "timeout", "died", "invalid", "crashed")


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
        What went wrong, if anything: failing cells, missing answers [-].
    messages : dict of str to str
        The checks' feedback per answer [-].
    seconds : float
        Wall-clock time of its run [s].
    """

    file: str
    scores: dict
    max_points: float
    status: str
    reason: str
    messages: dict
    seconds: float = 0.0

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


@contextlib.contextmanager
def time_limit(seconds: float):
    """Raise TimeoutError in the block after ``seconds`` (main thread only; else no limit)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def expire(signum, frame):
        raise TimeoutError(f"the check took longer than {seconds:g} s")

    previous = signal.signal(signal.SIGALRM, expire)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def score(assignment: Assignment, file: str, run: Run, limits: Limits) -> Row:
    """Check the answers of one run with the hidden checks and say what happened to it."""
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
        try:
            with time_limit(CHECK_SECONDS):
                feedback = q.check.check(answer)
            fraction = float(feedback.points) / float(feedback.max_points)
            scores[q.name] = q.points * fraction if 0 <= fraction <= 1 else 0.0
            messages[q.name] = str(feedback.message)
        except Exception as exc:   # a check that breaks on an odd answer gives no points
            messages[q.name] = f"the check failed on this answer ({type(exc).__name__}: {exc})"
    status, problems = _outcome(run, limits)
    if missing and status != "invalid":
        problems.append("no answer: " + ", ".join(missing))
    return Row(file, scores, assignment.max_points, status, "; ".join(problems), messages,
               run.seconds)


def _outcome(run: Run, limits: Limits) -> tuple[str, list[str]]:
    """Status and the problems worth reporting, from the runner's events."""
    kinds = {e.get("event"): e for e in run.events}
    cells = [e.get("index") for e in run.events if e.get("event") == "cell"]
    last = f"cell {cells[-1] + 1}" if cells and isinstance(cells[-1], int) else "kernel start"
    errors = [f"cell {e.get('index', -1) + 1}: {e.get('ename')}"
              + (f": {e.get('evalue')}" if e.get("evalue") else "")
              for e in run.events if e.get("event") == "error"]
    if len(errors) > 3:
        errors = [*errors[:3], f"and {len(errors) - 3} more failing cells"]
    if "invalid" in kinds:
        return "invalid", [str(kinds["invalid"].get("reason", "not a notebook"))]
    if run.timed_out:
        return "timeout", [f"time limit of {limits.timeout:g} s reached in {last}", *errors]
    if "died" in kinds:
        return "died", [f"the kernel died in {last} (os._exit, a signal or a crash); "
                        "scored on the answers before it", *errors]
    if "stuck" in kinds:
        return "timeout", [f"{last} ran past {limits.per_cell} s and ignored the interrupt; "
                           "scored on the answers before it", *errors]
    if "done" not in kinds:
        tail = run.stderr.strip().splitlines()[-1:] or [f"exit status {run.returncode}"]
        return "crashed", [f"the run stopped in {last}: {tail[0][:300]}", *errors]
    return ("error" if errors else "ok"), errors


def _cell(value) -> str:
    """A CSV field that a spreadsheet will not read as a formula."""
    text = " ".join(str(value).split())
    return "'" + text if text[:1] in ("=", "+", "-", "@") else text


def write_csv(rows: list[Row], names: list[str], out: Path) -> None:
    """One row per submission: file, total, max, a column per answer, status, reason."""
    tmp = Path(out).with_suffix(".csv.part")
    with open(tmp, "w", newline="", encoding="utf-8") as f:
        writer = csv.writer(f)
        writer.writerow(["file", "total", "max", *names, "status", "reason"])
        for row in rows:
            writer.writerow([_cell(row.file), f"{row.total:g}", f"{row.max_points:g}",
                             *(f"{row.scores[n]:g}" for n in names), row.status,
                             _cell(row.reason)])
    os.replace(tmp, out)


def warn_if_exposed(paths, advice: str) -> None:
    """Warn about each of ``paths`` that any user of the machine can read."""
    for path in paths:
        if readable_by_others(path):
            print(f"WARNING: {path} is readable by other users, so a submission run without "
                  f"bubblewrap can read it: {advice}", file=sys.stderr)


def grade_files(assignment: Assignment, files: list[Path], limits: Limits, jobs: int,
                sandbox: Sandbox | None = None, progress=None) -> list[Row]:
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
    """
    own = sandbox is None
    sandbox = sandbox or Sandbox(jobs)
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
                rows[f] = score(assignment, f.name, run, limits)   # here, in the main thread
                if progress:
                    progress(rows[f])
        return [rows[f] for f in files]
    finally:
        if own:
            sandbox.close()


def _report(row: Row) -> None:
    print(f"{row.file}: {row.total:g}/{row.max_points:g} {row.status} ({row.seconds:.1f} s)"
          + (f" {row.reason}" if row.reason else ""), file=sys.stderr)


def main(argv: list[str] | None = None) -> int:
    """The command line; returns the exit status."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("submissions", type=Path, help="folder of submitted .ipynb files")
    parser.add_argument("--source", type=Path, required=True, help="the assignment source")
    parser.add_argument("--out", type=Path, default=Path("grades.csv"))
    parser.add_argument("--timeout", type=float, default=60.0,
                        help="seconds per submission, kernel start included (default 60)")
    parser.add_argument("--cell-timeout", type=float, default=None,
                        help="seconds per cell before an interrupt (default: timeout/2)")
    parser.add_argument("--memory", type=parse_memory, default=2**30,
                        help="memory per process, e.g. 1GB (default)")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    args = parser.parse_args(argv)
    if not args.submissions.is_dir():
        parser.error(f"{args.submissions} is not a folder")
    limits = Limits(args.timeout, args.memory, args.cell_timeout)
    files = sorted(p for p in args.submissions.glob("*.ipynb"))
    try:
        assignment = load(args.source)
        sandbox = Sandbox(args.jobs)
    except (SourceError, SandboxError) as exc:
        print(f"grade: {exc}", file=sys.stderr)
        return 2
    start = time.monotonic()
    with sandbox:
        print(sandbox.describe(), file=sys.stderr)
        key = args.source.resolve().parents[1] / "keys" / f"{args.source.stem}.json"
        warn_if_exposed([args.source, key], "chmod 700 the instructor/ folder")
        if not sandbox.bwrap:
            warn_if_exposed([args.submissions], "chmod 700 the submissions folder, or one "
                            "submission can copy another's answers")
        rows = grade_files(assignment, files, limits, args.jobs, sandbox, progress=_report)
    write_csv(rows, assignment.names, args.out)
    took = time.monotonic() - start
    print(f"{len(rows)} submissions graded in {took:.1f} s with {args.jobs} jobs "
          f"({took / max(1, len(rows)):.1f} s each); wrote {args.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
