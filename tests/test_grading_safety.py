"""The grader's own fences, one at a time, without a batch: issue 15's items 1 to 5 and 7.

Each test builds the one hostile thing it needs (a process with a name that
is not UTF-8, a forged record, a FIFO, a planted symlink, an output folder
others can write, a name a spreadsheet reads as a formula) and asserts what
the grader does with it.  The batch in ``test_grading.py`` sends the same
things through ``grade`` end to end.
"""

from __future__ import annotations

import csv
import json
import os
import resource
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from ctrlmodels.exercises._units import UNIT_CACHE_VARIABLE  # noqa: E402
from instructor import checks, grade, lms, sandbox  # noqa: E402

SOURCE = ROOT / "instructor" / "sources" / "01-circuits-and-mechanics.ipynb"
NONCE = "ab" * 16


# ---------------------------------------------------------------- 1: /proc


def test_a_process_named_with_bytes_that_are_not_utf8_is_listed():
    code = ("import ctypes, time; ctypes.CDLL(None).prctl(15, b'\\xff\\xfe-x', 0, 0, 0); "
            "print(flush=True); time.sleep(60)")
    proc = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE)
    try:
        proc.stdout.readline()   # renamed
        assert Path(f"/proc/{proc.pid}/comm").read_bytes() == b"\xff\xfe-x\n"
        assert (proc.pid, os.getuid()) in set(sandbox._processes())
    finally:
        proc.kill()
        proc.wait()


# ---------------------------------------------------------------- 2: records

FORGED = [{"event": "error", "index": "boom"}, {"event": "error", "index": 1, "ename": ["x"],
                                                "evalue": "v"},
          {"event": "cell", "index": "boom"}, {"event": "cell", "index": True},
          {"event": "cell", "index": -1}, {"event": "cell", "index": 2, "extra": 1},
          {"event": "kernel", "pid": "1"}, {"event": "invalid", "reason": 7},
          {"event": "answers", "index": 0, "answers": ["no dict"]},
          {"event": "died", "index": 1.5}, {"event": 5}, {"event": "unknown"}, {}]


@pytest.mark.parametrize("record", FORGED, ids=[json.dumps(r) for r in FORGED])
def test_a_record_with_a_field_of_the_wrong_type_is_dropped(tmp_path, record):
    good = {"nonce": NONCE, "event": "cell", "index": 0}
    lines = [good, {"nonce": NONCE, **record}, {**good, "index": 1}]
    (tmp_path / "out").write_text("".join(json.dumps(r) + "\n" for r in lines))
    assert sandbox._read_events(tmp_path / "out", NONCE) == [lines[0], lines[2]]


def test_every_record_the_runner_writes_passes():
    kinds = {"kernel": {"pid": 12}, "cell": {"index": 0},
             "error": {"index": 3, "ename": "ValueError", "evalue": ""},
             "answers": {"index": 3, "answers": {"tau": 1.0}}, "died": {"index": 4},
             "stuck": {"index": 4}, "invalid": {"reason": "empty file"}, "done": {}}
    assert set(kinds) == set(sandbox.SCHEMA)
    assert all(sandbox.valid_record({"nonce": NONCE, "event": e, **f}, NONCE)
               for e, f in kinds.items())
    assert sandbox.valid_record({"nonce": NONCE, "event": "kernel", "pid": None}, NONCE)


@pytest.mark.parametrize("record", FORGED, ids=[json.dumps(r) for r in FORGED])
def test_the_outcome_of_forged_events_is_told_without_a_crash(record):
    run = sandbox.Run({}, [{"event": "cell", "index": 0}, record, {"event": "done"}])
    status, problems = grade._outcome(run, sandbox.Limits())
    assert status in grade.STATUSES
    assert all(isinstance(p, str) for p in problems)


# ---------------------------------------------------------------- 5: FIFO and folders


@pytest.mark.parametrize("make, kind", [(os.mkfifo, "a FIFO"), (os.mkdir, "a folder")])
def test_a_fifo_or_a_folder_named_ipynb_is_refused_at_once(tmp_path, make, kind):
    make(tmp_path / "x.ipynb")
    result = []
    worker = threading.Thread(daemon=True, target=lambda: result.append(
        sandbox._copy_submission(tmp_path / "x.ipynb", tmp_path / "copy.ipynb")))
    worker.start()
    worker.join(10)
    assert len(result) == 1 and result[0].startswith(f"not a regular file but {kind}")
    assert not (tmp_path / "copy.ipynb").exists()


def test_a_regular_submission_is_still_copied(tmp_path):
    (tmp_path / "x.ipynb").write_text("{}")
    assert sandbox._copy_submission(tmp_path / "x.ipynb", tmp_path / "copy.ipynb") is None
    assert (tmp_path / "copy.ipynb").read_text() == "{}"


# ---------------------------------------------------------------- 4: writing the CSV


def row(file="alice.ipynb", reason=""):
    return grade.Row(file, {"tau": 1.0}, 2.0, "ok", reason, {"tau": "right"})


def test_the_csv_is_not_written_through_a_planted_symlink(tmp_path):
    victim = tmp_path / "victim"
    victim.write_text("untouched")
    out = tmp_path / "out"
    out.mkdir()
    (out / "grades.csv.part").symlink_to(victim)
    (out / "grades.csv").symlink_to(victim)
    grade.write_csv([row()], ["tau"], out / "grades.csv")
    assert victim.read_text() == "untouched"
    assert not (out / "grades.csv").is_symlink()
    assert (out / "grades.csv").read_text().startswith("file,total,max,tau,status,reason")
    assert sorted(p.name for p in out.iterdir()) == ["grades.csv", "grades.csv.part"]


@pytest.mark.parametrize("mode, problem", [
    (0o700, None), (0o755, None), (0o1777, None),
    (0o777, "can be written by other users and is not sticky"),
    (0o770, "can be written by other users and is not sticky")])
def test_an_output_folder_others_can_write_is_refused_unless_sticky(tmp_path, mode, problem):
    folder = tmp_path / "out"
    folder.mkdir()
    folder.chmod(mode)
    found = grade.folder_problem(folder)
    assert found is None if problem is None else problem in found


def submissions_folder(tmp_path) -> Path:
    folder = tmp_path / "subs"
    folder.mkdir()
    (folder / "a.ipynb").write_text("{}")
    return folder


@pytest.mark.parametrize("out, words", [("missing/grades.csv", "missing does not exist"),
                                        ("shared/grades.csv", "can be written by other users")])
def test_a_bad_out_folder_stops_grade_before_any_grading(tmp_path, capsys, out, words):
    (tmp_path / "shared").mkdir(mode=0o777)
    (tmp_path / "shared").chmod(0o777)
    start = time.monotonic()
    status = grade.main([str(submissions_folder(tmp_path)), "--source", str(SOURCE),
                         "--out", str(tmp_path / out)])
    assert status == 2
    assert words in capsys.readouterr().err
    assert time.monotonic() - start < 5   # no source loaded, no sandbox made


def test_an_empty_submissions_folder_is_an_error(tmp_path, capsys):
    (tmp_path / "subs").mkdir()
    (tmp_path / "subs" / "notes.txt").write_text("")
    status = grade.main([str(tmp_path / "subs"), "--source", str(SOURCE),
                         "--out", str(tmp_path / "g.csv")])
    assert status == 1
    assert "no *.ipynb in" in capsys.readouterr().err


# ---------------------------------------------------------------- 7: names and folders


NAMES = ["=HYPERLINK(1).ipynb", "'=HYPERLINK(1).ipynb", "a  b.ipynb", "a b.ipynb",
         "new\nline.ipynb", "bad\udcff.ipynb", "alice/ex.ipynb", '"quoted", too.ipynb',
         "-1+1.ipynb", " lead.ipynb"]


def test_file_names_are_written_exactly_and_never_collapse(tmp_path):
    grade.write_csv([row(n) for n in NAMES], ["tau"], tmp_path / "g.csv")
    with open(tmp_path / "g.csv", newline="", encoding="utf-8",
              errors="surrogateescape") as f:
        files = [r["file"] for r in csv.DictReader(f)]
    assert files == NAMES
    assert b"bad\xff.ipynb" in (tmp_path / "g.csv").read_bytes()   # the name's own bytes


@pytest.mark.parametrize("reason", ["=1+1", "+1", "-1", "@SUM(1)", "\t=1"])
def test_a_reason_that_would_be_a_formula_is_quoted_for_spreadsheets(tmp_path, reason):
    grade.write_csv([row(reason=reason)], ["tau"], tmp_path / "g.csv")
    with open(tmp_path / "g.csv", newline="", encoding="utf-8") as f:
        read, = csv.DictReader(f)
    assert read["reason"] == "'" + reason.strip()


def test_submissions_are_found_in_any_case_and_in_subfolders(tmp_path):
    folder = tmp_path / "subs"
    outside = tmp_path / "outside"
    for path in ("subs/A.IPYNB", "subs/b.ipynb", "subs/carol_123_assignsubmission_file/ex.ipynb",
                 "subs/.ipynb_checkpoints/b-checkpoint.ipynb", "subs/notes.txt",
                 "outside/secret.ipynb"):
        (tmp_path / path).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / path).write_text("{}")
    (folder / "d.ipynb").mkdir()
    (folder / "linked").symlink_to(outside)   # not followed
    found = [p.relative_to(folder).as_posix() for p in grade.find_submissions(folder)]
    assert found == ["A.IPYNB", "b.ipynb", "carol_123_assignsubmission_file/ex.ipynb",
                     "d.ipynb"]


def test_feedback_files_are_named_safely_and_apart():
    taken = set()
    names = [grade.feedback_name(n, taken) for n in
             [*NAMES, "../../etc/passwd.ipynb", ".hidden.ipynb", "a_b.ipynb", "a?b.ipynb"]]
    assert len(set(names)) == len(names)
    assert all("/" not in n and not n.startswith(".") and n.endswith(".md") for n in names)
    assert all(n.isascii() and n.isprintable() for n in names)
    assert grade.feedback_name("alice.ipynb", set()) == "alice.md"


def test_feedback_shows_a_message_as_text_not_as_markup():
    assert grade._markdown("<img src=x onerror=alert(1)> [a](http://x) `c`") == \
        "&lt;img src=x onerror=alert(1)&gt; \\[a\\](http://x) \\`c\\`"


# ---------------------------------------------------------------- 6: the sandbox required


def test_the_sandbox_binds_nothing_of_the_clone_but_the_package_and_the_environment():
    box = object.__new__(sandbox.Sandbox)   # only the command line, no probe
    box.bwrap, box.python, box.sites = True, sys.executable, []
    args = box._wrap(Path("/tmp/home"))
    binds = [args[i + 1] for i, a in enumerate(args) if a in ("--ro-bind", "--bind")]
    inside = [b for b in binds if Path(b).resolve().is_relative_to(ROOT)]
    assert str(ROOT / "ctrlmodels") in inside
    for path in (ROOT, ROOT / "instructor", ROOT / "tests", ROOT / "notebooks",
                 Path(sys.prefix) / "pycache", Path(sys.prefix) / "derivation-cache"):
        assert not any(path.resolve().is_relative_to(Path(b).resolve()) for b in inside), path
    for private in ("/tmp", "/dev/shm", "/var/tmp"):
        assert args[args.index(private) - 1] == "--tmpfs"
    assert "--unshare-all" in args and "--die-with-parent" in args


def test_grade_refuses_to_run_without_bubblewrap(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("PATH", str(tmp_path))   # no bwrap to be found
    status = grade.main([str(submissions_folder(tmp_path)), "--source", str(SOURCE),
                         "--out", str(tmp_path / "g.csv")])
    err = capsys.readouterr().err
    assert status == 2
    assert "bubblewrap (bwrap) is not installed" in err
    assert "apt-get install bubblewrap" in err and "--unsafe-no-sandbox" in err
    assert not (tmp_path / "g.csv").exists()


@pytest.fixture
def fake_bwrap():
    """A folder with a bwrap that is installed but does not work (as where user namespaces
    are off), where the submissions' user ids may run it."""
    import shutil
    import tempfile
    folder = Path(tempfile.mkdtemp(prefix="fake-bwrap-"))
    folder.chmod(0o755)
    bwrap = folder / "bwrap"
    bwrap.write_text("#!/bin/sh\necho 'bwrap: No permissions to create new namespace' >&2\n"
                     "exit 1\n")
    bwrap.chmod(0o755)
    yield folder
    shutil.rmtree(folder)


def test_grade_refuses_to_run_with_a_bubblewrap_that_does_not_work(tmp_path, capsys,
                                                                   monkeypatch, fake_bwrap):
    monkeypatch.setenv("PATH", str(fake_bwrap))
    start = time.monotonic()
    status = grade.main([str(submissions_folder(tmp_path)), "--source", str(SOURCE),
                         "--out", str(tmp_path / "g.csv")])
    err = capsys.readouterr().err
    assert status == 2
    assert (f"bubblewrap ({fake_bwrap / 'bwrap'}) is installed but cannot run a "
            "submission here") in err
    assert "bwrap: No permissions to create new namespace" in err   # what bwrap said
    assert "--unsafe-no-sandbox" in err
    assert not (tmp_path / "g.csv").exists()
    assert time.monotonic() - start < 5   # refused before loading the source


@pytest.mark.integration
def test_unsafe_no_sandbox_runs_without_a_bubblewrap_that_does_not_work(tmp_path, monkeypatch,
                                                                        fake_bwrap):
    monkeypatch.setenv("PATH", str(fake_bwrap))
    with sandbox.Sandbox(1, use_bwrap=None) as box:   # what --unsafe-no-sandbox asks for
        assert box.bwrap is False
        assert box._wrap(tmp_path) == []


UNIT_CACHE_SEEN = """import os
from ctrlmodels.exercises import _units
folder = str(_units.registry().get().cache_folder)
seen = [folder, sorted(os.listdir(folder)) if os.path.isdir(folder) else None]"""


@pytest.mark.integration
def test_each_run_gets_its_own_copy_of_the_graders_unit_cache(tmp_path, monkeypatch):
    import nbformat
    cache = tmp_path / "units"
    cache.mkdir(mode=0o700)
    monkeypatch.setenv(UNIT_CACHE_VARIABLE, str(cache))
    notebook = tmp_path / "seen.ipynb"
    nbformat.write(nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(UNIT_CACHE_SEEN)]),
                   notebook)
    with sandbox.Sandbox(1) as box:   # warms the cache for the runs' Python
        warmed = {p.name: p.stat().st_mtime_ns for p in cache.iterdir()}
        run = box.run(notebook, ["seen"], sandbox.Limits())
    folder, names = run.answers["seen"]
    assert Path(folder).name == sandbox.UNIT_CACHE and not Path(folder).is_relative_to(cache)
    assert names == sorted(warmed)   # the kernel found its registry there and wrote nothing
    assert {p.name: p.stat().st_mtime_ns for p in cache.iterdir()} == warmed


def test_a_unit_cache_others_can_write_stops_the_grader(tmp_path, monkeypatch):
    cache = tmp_path / "units"
    cache.mkdir(mode=0o700)
    cache.chmod(0o777)
    monkeypatch.setenv(UNIT_CACHE_VARIABLE, str(cache))
    with pytest.raises(sandbox.SandboxError, match="CTRLMODELS_UNIT_CACHE=.* no one else"):
        sandbox.Sandbox(1)


def test_the_ci_script_installs_bubblewrap():
    script = (ROOT / ".ci" / "run").read_text()
    assert "apt-get install -y -qq chromium bubblewrap" in script
    assert "command -v bwrap" in script


# ---------------------------------------------------------------- a crash told to students

# what a runner's error output can hold: the grader's paths (bubblewrap's errors, a traceback
# of the grader), even a hidden check's text if an instructor's code ever printed it there
CRASH = ("Traceback (most recent call last):\n  File \"/home/prof/course/instructor/grade.py\""
         ", line 9\nbwrap: Can't find source path /home/prof/course/instructor/sources/"
         "01.ipynb: check(\"tau\", Numeric(rc.tau, \"s\"))")


def crashed_row():
    import nbformat
    from instructor.source import Assignment, Question
    assignment = Assignment(Path("/home/prof/course/instructor/sources/01.ipynb"),
                            nbformat.v4.new_notebook(),
                            (Question("tau", 2.0, "What is tau?", None),))
    run = sandbox.Run({}, [{"event": "kernel", "pid": 5}, {"event": "cell", "index": 1}],
                      returncode=1, stderr=CRASH)
    return grade.score(assignment, "x.ipynb", run, sandbox.Limits(), checker=None), assignment


def test_a_crash_tells_students_where_it_stopped_and_nothing_of_the_grader(tmp_path):
    row, assignment = crashed_row()
    assert row.status == "crashed"
    student_sees = [json.loads(lms.gradescope(row, assignment.questions))["output"],
                    grade.feedback(row, assignment)]
    for text in student_sees:
        assert "the run stopped in cell 2 (the grader could not finish running the notebook)" \
            in text
        for secret in ("/home/prof", "instructor", "check(", "Numeric", "bwrap", "Traceback"):
            assert secret not in text, (secret, text)
    # the instructor's CSV keeps what the runner said last
    grade.write_csv([row], ["tau"], tmp_path / "g.csv")
    with open(tmp_path / "g.csv", newline="", encoding="utf-8") as f:
        read, = csv.DictReader(f)
    assert read["reason"].startswith("the run stopped in cell 2")
    assert read["reason"].endswith("the runner's error output ends: bwrap: Can't find source "
                                   "path /home/prof/course/instructor/sources/01.ipynb: "
                                   'check("tau", Numeric(rc.tau, "s"))')


# ---------------------------------------------------------------- 3: the checks in a child


@pytest.mark.integration
def test_a_check_that_balloons_is_killed_in_its_own_process_and_the_next_one_runs():
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    with checks.Checker(SOURCE, seconds=2) as checker:
        assert checker.check("tau", "0.001 s")[0] == 1.0   # loaded (slow under load)
        start = time.monotonic()
        fraction, message = checker.check("G", "((s+b)**20+(s+k)**20+(m+s)**20)**20")
        took = time.monotonic() - start
        assert (fraction, message) == (None, "the check took longer than 2 s on this answer "
                                             "and was stopped; 0 points")
        assert took < 2 + 3
        assert checker.check("G", "1/(m*s**2 + b*s + k)")[0] == 1.0
    assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before < 50_000   # [kB]


@pytest.mark.integration
def test_a_check_process_that_stops_answering_is_killed_and_replaced(monkeypatch):
    monkeypatch.setattr(checks, "REPLY_MARGIN", 1.0)
    with checks.Checker(SOURCE, seconds=2) as checker:
        assert checker.check("tau", "0.001 s")[0] == 1.0
        first = checker._proc
        os.kill(first.pid, signal.SIGSTOP)   # the server itself hangs
        start = time.monotonic()
        fraction, message = checker.check("tau", "0.001 s")
        assert (fraction, message) == (None, "the check gave no result within 2 s; 0 points")
        assert time.monotonic() - start < 2 + 1 + 2
        assert first.poll() == -signal.SIGKILL
        assert checker.check("tau", "0.001 s")[0] == 1.0   # from a new server


HOSTILE_CHECK = '''
import os, sys, time
from types import SimpleNamespace

class Hostile:
    """A check that does to itself what an answer could make a real check do."""

    def check(self, answer):
        print("a check's own output")   # must not mix with the replies
        if answer == "hog":
            hog = bytearray(4 * 2**30)
        elif answer == "sleep":
            time.sleep(100)
        elif answer == "exit":
            os._exit(3)
        elif answer == "raise":
            raise KeyboardInterrupt("no")
        return SimpleNamespace(points=1.0, max_points=1.0, message=f"fine: {answer}")

check("x", Hostile())
'''


@pytest.fixture(scope="module")
def hostile_checker(tmp_path_factory):
    import nbformat
    nb = nbformat.v4.new_notebook(cells=[
        nbformat.v4.new_markdown_cell("What is x?"),
        nbformat.v4.new_code_cell("x = 1  # SOLUTION", metadata={"grading": {"answer": "x",
                                                                             "points": 1}}),
        nbformat.v4.new_code_cell(HOSTILE_CHECK, metadata={"tags": ["hidden-check"]})])
    path = tmp_path_factory.mktemp("hostile") / "hostile.ipynb"
    nbformat.write(nb, path)
    with checks.Checker(path, seconds=2, memory=200 * 2**20) as checker:   # one for all
        assert checker.check("x", "first") == (1.0, "fine: first")   # loaded
        yield checker


@pytest.mark.integration
@pytest.mark.parametrize("answer, message", [
    ("hog", "the check ran out of memory on this answer; 0 points"),
    ("sleep", "the check took longer than 2 s on this answer and was stopped; 0 points"),
    ("exit", "the check stopped on this answer (no result); 0 points"),
    ("raise", "the check failed on this answer (KeyboardInterrupt: no)")])
def test_a_check_that_hogs_sleeps_exits_or_raises_costs_only_its_answer(hostile_checker,
                                                                        answer, message):
    server = hostile_checker._proc.pid
    start = time.monotonic()
    assert hostile_checker.check("x", answer) == (None, message)
    assert time.monotonic() - start < 2 + 3
    assert hostile_checker.check("x", "ok") == (1.0, "fine: ok")
    assert hostile_checker._proc.pid == server   # the same server, still there
