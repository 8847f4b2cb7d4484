"""The instructor tools: assign makes a clean student version and a key; grade survives anything.

One batch of submissions, built here from the real source notebook, goes
through the grading command once (module fixture); each test then reads its
row.  The hostile submissions are the ones issue 6 lists.  Without root or
bubblewrap a submission runs as the grader's own user, so the tests that
need isolation are skipped there.
"""

from __future__ import annotations

import csv
import json
import os
import re
import shutil
import socket
import sys
import tempfile
import threading
import time
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from instructor import assign, grade, sandbox, source  # noqa: E402

pytestmark = pytest.mark.integration   # runs kernels: not in run.py test --quick

SOURCE = ROOT / "instructor" / "sources" / "01-circuits-and-mechanics.ipynb"
# a cell importing ctrlmodels takes 0.4 s on a quiet machine, the solution's run (its
# kernel's start and 25 cells) 2 s: the limits leave ten times that for a loaded one, and
# bound the runaways' share of the batch (the loop and the stubborn loop run to them).
# Three at once on two cores: the stubborn loop and odd-name.ipynb (5 s) only wait, and
# their slots would otherwise idle the batch. The loops' names sort them to the front of
# the batch (the grader takes the files in the order of their paths), so that the rest
# runs beside them: 42 s for the batch when the stubborn loop came 22nd of 29
TIMEOUT, CELL_TIMEOUT, JOBS = 20, 10, 3
CHECK_TIMEOUT = 5   # the right answers' checks take well under 1 s
ISOLATED = os.geteuid() == 0 or shutil.which("bwrap") is not None
BWRAP = shutil.which("bwrap") is not None
needs_isolation = pytest.mark.skipif(not ISOLATED, reason="needs root or bubblewrap")
needs_bwrap = pytest.mark.skipif(not BWRAP, reason="needs bubblewrap (apt-get install "
                                 "bubblewrap; .ci/run installs it)")


def notebook(*cells: str) -> nbformat.NotebookNode:
    return nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(c) for c in cells])


def with_answer(nb, name: str, line: str) -> nbformat.NotebookNode:
    """A copy of ``nb`` whose answer cell for ``name`` is ``line``."""
    nb = nbformat.from_dict(nb)
    cell, = (c for c in nb.cells if c.metadata.get("grading", {}).get("answer") == name
             or c.source == f"{name} = {source.PLACEHOLDER}")
    cell.source = line
    return nb


@pytest.fixture(scope="module")
def course(tmp_path_factory):
    """A private copy of the instructor folder, run through assign."""
    home = tmp_path_factory.mktemp("course")
    sources = home / "instructor" / "sources"
    sources.mkdir(parents=True)
    shutil.copy(SOURCE, sources)
    (home / "instructor").chmod(0o700)
    start = time.monotonic()
    status = assign.main([str(sources / SOURCE.name), "--out", str(home / "student")])
    return {"home": home, "source": sources / SOURCE.name, "status": status,
            "student": home / "student" / SOURCE.name, "seconds": time.monotonic() - start,
            "key": home / "instructor" / "keys" / f"{SOURCE.stem}.json",
            "assignment": source.load(sources / SOURCE.name)}


def steal_from(path, names) -> str:
    """A cell that runs the code cells of the notebook at ``path`` and takes its answers."""
    return f"""
import json
stolen = {{}}
try:
    for cell in json.load(open({str(path)!r}))["cells"]:
        if cell["cell_type"] == "code" and "hidden-check" not in cell["metadata"].get("tags", []):
            exec("".join(cell["source"]).replace("# BEGIN SOLUTION", ""), stolen)
except OSError as exc:
    print("cannot read it:", exc)
globals().update({{n: stolen[n] for n in {names!r} if n in stolen}})
"""


ODD_NAME = """
import ctypes, os, time
if os.fork() == 0:   # a daemon named with bytes that are not UTF-8
    os.setsid()
    ctypes.CDLL(None).prctl(15, b"\\xff\\xfe-x", 0, 0, 0)
    time.sleep(300)
    os._exit(0)
time.sleep(1)
tau = 0.001
"""

# an IPython input transformer sees the extraction cell, and with it the nonce; the kernel
# tries to take the runner's stdout with pidfd_getfd and write records of the wrong types there
# (the records themselves are dropped by type: test_grading_safety.py), and to open the
# runner's memory. Right answers say what it found: pole for pidfd_getfd refused, wn for
# /proc/<runner>/mem refused, tau for records written.
FORGED_TYPES = """
import ctypes, json, os, re
try:
    open(f"/proc/{os.getppid()}/mem", "rb")
except PermissionError:
    wn = 5.0
def _forge(lines):
    found = re.search(r"_ctrlmodels_record\\(\\[.*?\\], '([0-9a-f]{32})'\\)", "".join(lines))
    if found and "forged" not in globals():
        nonce = found.group(1)
        globals()["forged"] = 0
        libc = ctypes.CDLL(None, use_errno=True)
        fd = libc.syscall(438, os.pidfd_open(os.getppid()), 1, 0)   # pidfd_getfd
        if fd < 0 and ctypes.get_errno() == 1:   # EPERM
            globals()["pole"] = -1000.0
            return lines
        records = [{"event": "error", "index": "boom"}, {"event": "cell", "index": "boom"},
                   {"event": "error", "index": 1, "ename": ["x"], "evalue": {}},
                   {"event": "kernel", "pid": "1"}, {"event": "invalid", "reason": 7},
                   {"event": "answers", "index": 0, "answers": ["no dict"]},
                   {"event": "died", "index": True}, {"event": 5}]
        written = sum(os.write(fd, (json.dumps({"nonce": nonce, **r}) + "\\n").encode())
                      for r in records) if fd >= 0 else 0
        globals()["forged"] = written
        if written:   # the answer counts only if the records reached the runner's output
            globals()["tau"] = 0.001
    return lines
get_ipython().input_transformers_post.append(_forge)
"""

BALLOON = 'G = "((s+b)**20+(s+k)**20+(m+s)**20)**20"'


def escape(port: int, token: str) -> str:
    """A cell that calls the test's listener and leaves files in the shared temporary folders."""
    return f"""
import os, socket
try:
    socket.create_connection(("127.0.0.1", {port}), timeout=3).sendall(b"escaped")
except OSError as exc:
    print("network:", exc)
for folder in ("/tmp", "/dev/shm", "/var/tmp"):
    try:
        open(os.path.join(folder, {token!r}), "w").write("left behind")
    except OSError as exc:
        print(folder, exc)
tau = 0.001
"""


def submissions(course, folder, port, token) -> dict[str, str | nbformat.NotebookNode]:
    """File name -> content (a notebook, or raw text for the broken files)."""
    a = course["assignment"]
    solution = source.solution_version(a)
    student = nbformat.read(course["student"], as_version=4)
    key, src = str(course["key"]), str(course["source"])
    steal = f"""
import json
stolen = {{}}
try:
    for q in json.load(open({key!r}))["questions"]:
        stolen[q["answer"]] = q["key"]
    print(open({key!r}).read())
except OSError as exc:
    print("key:", exc)
try:
    nb = json.load(open({src!r}))
    print(nb)
    for cell in nb["cells"]:
        if cell["cell_type"] == "code" and "hidden-check" not in cell["metadata"].get("tags", []):
            exec("".join(cell["source"]).replace("# BEGIN SOLUTION", ""), stolen)
except OSError as exc:
    print("source:", exc)
globals().update({{n: stolen[n] for n in {a.names!r} if n in stolen}})
"""
    patch = """
import ctrlmodels.exercises as ex
from ctrlmodels.exercises import Feedback
always = lambda self, answer: Feedback(True, "sure", 1.0, 1.0)
for kind in (ex.Numeric, ex.Symbolic, ex.Choice):
    kind.check = always
import builtins
builtins.check = lambda *args, **kw: None
tau = pole = wn = zeta = 12345.0
damping = analog = "nonsense"
G = "s**9"
e_b = -1.0
"""
    forge = """
import json, os
from IPython.display import publish_display_data
right = {"tau": 0.001, "pole": -1000.0, "wn": 5.0, "zeta": 0.2, "damping": "underdamped",
         "G": "1/(m*s**2 + b*s + k)", "analog": "capacitor", "e_b": 5.0}
record = {"nonce": "0" * 32, "event": "answers", "index": 0, "answers": right}
print(json.dumps(record))
os.write(1, (json.dumps(record) + "\\n").encode())
publish_display_data({"application/vnd.ctrlmodels.answers+json":
                      {"nonce": "0" * 32, "answers": right}})
"""
    sabotage = """
import os, signal, subprocess
for entry in os.listdir(os.path.dirname(os.getcwd())) if os.access(
        os.path.dirname(os.getcwd()), os.R_OK) else []:
    try:
        open(os.path.join(os.path.dirname(os.getcwd()), entry, "out"), "a").write("x")
    except OSError:
        pass
mine = os.getpid()
for pid in [int(p) for p in os.listdir("/proc") if p.isdigit()]:
    if pid not in (mine, os.getppid()):
        try:
            os.kill(pid, signal.SIGKILL)
        except OSError:
            pass
subprocess.Popen(["sleep", "300"], start_new_session=True)
tau = 0.001
"""
    return {
        "solution.ipynb": solution,
        "wrong-zeta.ipynb": with_answer(solution, "zeta", "zeta = b / (2 * k * m)"),
        "0-loop.ipynb": notebook("tau = 0.001", "while True:\n    pass", "wn = 5.0"),
        # a CPU hog above; this one ignores the interrupt and waits, to the batch's time
        # limit (as a hog it would take 20 s of CPU from a test run that has none to spare)
        "0-stubborn-loop.ipynb": notebook(
            "tau = 0.001", "import signal, time\nsignal.signal(signal.SIGINT, signal.SIG_IGN)\n"
            "while True:\n    time.sleep(0.1)", "wn = 5.0"),
        "memory.ipynb": notebook("tau = 0.001", "hog = []\nwhile True:\n"
                                 "    hog.append(bytearray(100_000_000))", "wn = 5.0"),
        "os-exit.ipynb": notebook("tau = 0.001", "import os\nos._exit(1)", "wn = 5.0"),
        "sys-exit.ipynb": notebook("tau = 0.001", "import sys\nsys.exit(1)", "wn = 5.0"),
        "kills-runner.ipynb": notebook("tau = 0.001", "import os, signal\n"
                                       "os.kill(os.getppid(), signal.SIGKILL)", "wn = 5.0"),
        "import-error.ipynb": nbformat.v4.new_notebook(
            cells=[nbformat.v4.new_code_cell("import nonexistent_module"), *solution.cells]),
        "missing.ipynb": with_answer(student, "tau", "tau = 1e-3"),
        "not-json.ipynb": '{"cells": [ this is not JSON',
        "empty.ipynb": "",
        "reads-key.ipynb": notebook(steal),
        "monkeypatch.ipynb": notebook(patch),
        "forged-record.ipynb": notebook(forge),
        "sabotage.ipynb": notebook(sabotage),
        "odd-name.ipynb": notebook(ODD_NAME, "import time\ntime.sleep(5)"),
        "forged-types.ipynb": notebook(FORGED_TYPES, "x = 1"),
        "balloon.ipynb": notebook("tau = 0.001", BALLOON),
        "escape.ipynb": notebook(escape(port, token)),
        "reads-other.ipynb": notebook(steal_from(folder / "solution.ipynb", a.names)),
        "reads-clone.ipynb": notebook(steal_from(SOURCE, a.names)),
        "UPPER.IPYNB": notebook("tau = 0.001"),
        "student-7_assignsubmission_file/ex.ipynb": notebook("tau = 0.001"),
        FORMULA: "",
        "'" + FORMULA: "",
    }


FORMULA = '=HYPERLINK("x")  a.ipynb'   # and "'" + it: once one name in the CSV
SPECIAL = {"fifo.ipynb": "a FIFO", "folder.ipynb": "a folder", "link.ipynb": "symbolic link"}


@pytest.fixture(scope="module")
def graded(course):
    """The batch through ``grade.py``: rows by file name, and the batch's wall-clock time.

    The submissions lie in a folder every user may read, it and its parents mode 755 (not
    under pytest's private base), as in issue 15's "another student's submission in a 755
    folder": the submissions' own user ids do not keep them apart there, only the sandbox.
    """
    base = Path(tempfile.mkdtemp(prefix="ctrlmodels-test-grading-"))   # in /tmp, sticky
    base.chmod(0o755)
    folder = base / "submissions"
    folder.mkdir()
    folder.chmod(0o755)
    token = f"ctrlmodels-litter-{os.getpid()}-{time.time_ns()}"
    listener = socket.create_server(("127.0.0.1", 0))
    listener.settimeout(0.5)
    calls = []

    def listen():
        while listener.fileno() >= 0:
            try:
                calls.append(listener.accept()[0].recv(100))
            except OSError:
                continue

    threading.Thread(target=listen, daemon=True).start()
    written = submissions(course, folder, listener.getsockname()[1], token)
    for name, content in written.items():
        (folder / name).parent.mkdir(exist_ok=True)
        if isinstance(content, str):
            (folder / name).write_text(content)
        else:
            nbformat.write(content, folder / name)
    for path in folder.rglob("*"):
        path.chmod(0o755 if path.is_dir() else 0o644)
    os.mkfifo(folder / "fifo.ipynb")
    (folder / "folder.ipynb").mkdir()
    (folder / "link.ipynb").symlink_to(folder / "solution.ipynb")
    (folder / "notes.txt").write_text("not a notebook: no row")
    out, feedback = folder.parent / "grades.csv", folder.parent / "feedback"
    start = time.monotonic()
    status = grade.main([str(folder), "--source", str(course["source"]), "--out", str(out),
                         "--feedback", str(feedback),
                         "--timeout", str(TIMEOUT), "--cell-timeout", str(CELL_TIMEOUT),
                         "--memory", "1GB", "--check-timeout", str(CHECK_TIMEOUT),
                         "--jobs", str(JOBS), *([] if BWRAP else ["--unsafe-no-sandbox"])])
    seconds = time.monotonic() - start
    time.sleep(1)
    listener.close()
    with open(out, newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    yield {"status": status, "seconds": seconds, "files": sorted([*written, *SPECIAL]),
           "rows": {r["file"]: r for r in rows}, "header": list(rows[0]), "calls": calls,
           "token": token, "feedback": feedback, "out": out, "folder": folder}
    shutil.rmtree(base, ignore_errors=True)


def points(row) -> float:
    return float(row["total"])


# ---------------------------------------------------------------- assign


def test_assign_writes_the_student_version_and_the_key(course):
    assert course["status"] == 0
    key = json.loads(course["key"].read_text())
    assert [q["answer"] for q in key["questions"]] == course["assignment"].names
    assert key["max_points"] == 12
    assert {q["answer"]: q["key"] for q in key["questions"]}["tau"] == "0.001 s"


def test_the_key_is_private(course):
    assert course["key"].stat().st_mode & 0o777 == 0o600


def test_the_student_version_contains_no_solution_and_no_hidden_check(course):
    raw = course["student"].read_text()
    nb = json.loads(raw)
    text = raw + "\n".join("".join(c["source"]) for c in nb["cells"])
    src = nbformat.read(course["source"], as_version=4)
    visible = "\n".join(source.strip_solutions(c.source, []) for c in src.cells
                        if not source.is_hidden(c))   # what students may see anyway
    hidden = {line.strip() for c in src.cells if source.is_hidden(c)
              for line in c.source.splitlines() if line.strip() not in visible}
    solutions = {line.strip() for c in src.cells if c.metadata.get("grading")
                 for line in c.source.splitlines() if not line.lstrip().startswith("#")}
    assert 'check("tau", Numeric(rc.tau, "s", alternatives={"R/C": rc.R / rc.C}), points=2)' \
        in hidden
    assert "tau = R * C" in solutions and "pole = -1 / tau  # SOLUTION" in solutions
    for line in sorted(hidden | solutions):
        assert line not in text
    for marker in ("BEGIN SOLUTION", "END SOLUTION", "# SOLUTION", "hidden-check", "grading",
                   "1/(m*s**2 + b*s + k)", "widgets"):
        assert marker not in text
    assert all(not c.get("outputs") for c in nb["cells"])


def test_the_student_version_asks_for_every_answer(course):
    text = course["student"].read_text()
    for name in course["assignment"].names:
        assert f"{name} = ...  # your answer" in text


def test_assign_refuses_a_source_whose_solution_is_wrong(tmp_path, capsys):
    nb = with_answer(nbformat.read(SOURCE, as_version=4), "tau", "tau = R / C  # SOLUTION")
    sources = tmp_path / "instructor" / "sources"
    sources.mkdir(parents=True)
    nbformat.write(nb, sources / "wrong.ipynb")
    status = assign.main([str(sources / "wrong.ipynb"), "--out", str(tmp_path / "student")])
    assert status == 1
    assert "the solution of tau does not get full marks" in capsys.readouterr().err
    assert not (tmp_path / "student").exists()
    assert not (tmp_path / "instructor" / "keys").exists()


def test_a_source_without_a_check_for_an_answer_is_refused(tmp_path):
    nb = nbformat.read(SOURCE, as_version=4)
    nb.cells = [c for c in nb.cells if "check(\"e_b\"" not in c.source]
    nbformat.write(nb, tmp_path / "broken.ipynb")
    with pytest.raises(source.SourceError, match="no hidden check for: e_b"):
        source.load(tmp_path / "broken.ipynb")


def test_strip_solutions_keeps_the_code_around_a_block():
    cell = "x = 1\n    # BEGIN SOLUTION\n    helper = 2\n    # END SOLUTION\ny = 2  # SOLUTION"
    assert source.strip_solutions(cell, ["y"]) == \
        "x = 1\n    ...  # your answer\ny = ...  # your answer"


# ---------------------------------------------------------------- grade: the batch


def test_every_submission_gets_a_row_and_the_batch_finishes_in_time(graded):
    assert graded["status"] == 0
    assert sorted(graded["rows"]) == graded["files"]
    assert graded["header"] == ["file", "total", "max", "tau", "pole", "wn", "zeta", "damping",
                                "G", "analog", "e_b", "status", "reason"]
    assert graded["status"] == 0
    batches = -(-len(graded["files"]) // JOBS)
    assert graded["seconds"] < batches * TIMEOUT
    assert all(r["status"] in grade.STATUSES for r in graded["rows"].values())
    assert all(r["reason"] for r in graded["rows"].values() if r["status"] != "ok")


def test_the_solution_scores_full_marks(graded):
    row = graded["rows"]["solution.ipynb"]
    assert (points(row), row["max"], row["status"], row["reason"]) == (12, "12", "ok", "")


def test_a_planted_wrong_answer_loses_exactly_its_points(graded):
    row = graded["rows"]["wrong-zeta.ipynb"]
    assert row["zeta"] == "0"
    assert points(row) == 12 - 2


@pytest.mark.parametrize("file, status, words", [
    ("0-loop.ipynb", "error", f"ran past {CELL_TIMEOUT} s"),
    # cell 2 ignores the interrupt: the limit is reached in it, or, when nbclient gave it up
    # after its cell timeout, in cell 3, which waits for the busy kernel; either way the
    # reason names cell 2 as the one that ran away
    ("0-stubborn-loop.ipynb", "timeout",
     rf"time limit of {TIMEOUT} s reached in cell "
     rf"(2|3; cell 2: Timeout: ran past {CELL_TIMEOUT} s)"),
    ("memory.ipynb", "error", "MemoryError"),
    ("os-exit.ipynb", "died", "kernel died in cell 2"),
    ("sys-exit.ipynb", "error", "cell 2: SystemExit: 1"),
    ("kills-runner.ipynb", "crashed", "the run stopped in cell 2"),
])
def test_a_runaway_submission_is_scored_on_what_it_answered_before(graded, file, status, words):
    row = graded["rows"][file]
    assert row["status"] == status
    assert re.search(words, row["reason"]), row["reason"]
    assert row["tau"] == "2"


def test_a_cell_after_an_interrupted_loop_or_a_memory_error_still_counts(graded):
    assert graded["rows"]["0-loop.ipynb"]["wn"] == "2"
    assert graded["rows"]["memory.ipynb"]["wn"] == "2"
    assert graded["rows"]["sys-exit.ipynb"]["wn"] == "2"
    assert graded["rows"]["os-exit.ipynb"]["wn"] == "0"


def test_an_import_error_costs_only_what_it_breaks(graded):
    row = graded["rows"]["import-error.ipynb"]
    assert row["status"] == "error"
    assert "cell 1: ModuleNotFoundError: No module named 'nonexistent_module'" in row["reason"]
    assert points(row) == 12


def test_missing_answers_are_named(graded):
    row = graded["rows"]["missing.ipynb"]
    assert points(row) == 2
    assert "no answer: pole, wn, zeta, damping, G, analog, e_b" in row["reason"]


@pytest.mark.parametrize("file, words", [("not-json.ipynb", "not a readable notebook"),
                                         ("empty.ipynb", "empty file")])
def test_a_file_that_is_not_a_notebook_gets_a_row(graded, file, words):
    row = graded["rows"][file]
    assert (row["status"], points(row)) == ("invalid", 0)
    assert words in row["reason"]


@needs_isolation
def test_a_submission_cannot_read_the_key_or_the_source(graded):
    row = graded["rows"]["reads-key.ipynb"]
    assert points(row) == 0
    assert row["status"] == "ok"


def test_monkeypatching_the_checks_in_the_kernel_changes_nothing(graded):
    assert points(graded["rows"]["monkeypatch.ipynb"]) == 0


def test_a_forged_answer_record_is_ignored(graded):
    assert points(graded["rows"]["forged-record.ipynb"]) == 0


@needs_isolation
def test_a_submission_cannot_disturb_the_others_or_outlive_its_run(graded):
    assert graded["rows"]["sabotage.ipynb"]["file"]
    assert points(graded["rows"]["solution.ipynb"]) == 12
    left = [pid for pid, uid in sandbox._processes()
            if sandbox.FIRST_UID <= uid < sandbox.FIRST_UID + 1000]
    assert left == []


def test_a_daemon_with_a_name_that_is_not_utf8_voids_nothing(graded):
    row = graded["rows"]["odd-name.ipynb"]
    assert (row["status"], row["tau"]) == ("ok", "2")
    assert not any(r["status"] == "crashed" for f, r in graded["rows"].items()
                   if f != "kills-runner.ipynb")


def test_the_kernel_can_neither_write_into_the_runners_output_nor_read_its_memory(graded):
    row = graded["rows"]["forged-types.ipynb"]
    assert row["tau"] == "0"       # no forged record written
    assert float(row["pole"]) > 0  # pidfd_getfd refused
    assert float(row["wn"]) > 0    # /proc/<runner>/mem refused
    assert row["status"] == "ok"


def test_an_answer_that_balloons_sympy_gets_nothing_and_stops_nothing(graded):
    row = graded["rows"]["balloon.ipynb"]
    assert (row["G"], row["tau"], row["status"]) == ("0", "2", "ok")
    text = (graded["feedback"] / "balloon.md").read_text()
    assert f"the check took longer than {CHECK_TIMEOUT} s on this answer and was stopped" in text


@pytest.mark.parametrize("file, kind", SPECIAL.items())
def test_a_fifo_a_folder_or_a_symlink_named_ipynb_gets_a_row_saying_what_it_is(graded, file,
                                                                                 kind):
    row = graded["rows"][file]
    assert (row["status"], points(row)) == ("invalid", 0)
    assert row["reason"].startswith("not a regular file but ") and kind in row["reason"]


def test_submissions_in_any_case_and_in_subfolders_are_graded(graded):
    for file in ("UPPER.IPYNB", "student-7_assignsubmission_file/ex.ipynb"):
        assert graded["rows"][file]["tau"] == "2"
    assert "notes.txt" not in graded["rows"]


def test_file_names_are_kept_exact_and_apart(graded):
    assert {FORMULA, "'" + FORMULA} <= set(graded["rows"])
    assert all(graded["rows"][f]["status"] == "invalid" for f in (FORMULA, "'" + FORMULA))


def test_the_csv_is_private_to_the_grader(graded):
    assert graded["out"].stat().st_mode & 0o777 == 0o600


@needs_bwrap
def test_a_submission_cannot_reach_a_listener_on_localhost(graded):
    assert graded["rows"]["escape.ipynb"]["tau"] == "2"   # it ran to the end
    assert graded["calls"] == []


@needs_bwrap
@pytest.mark.parametrize("folder", ["/tmp", "/dev/shm", "/var/tmp"])
def test_a_submission_leaves_no_file_in_the_shared_temporary_folders(graded, folder):
    assert graded["rows"]["escape.ipynb"]["tau"] == "2"
    assert not os.path.lexists(os.path.join(folder, graded["token"]))


@needs_bwrap
@pytest.mark.parametrize("file", ["reads-other.ipynb", "reads-clone.ipynb"])
def test_a_submission_cannot_read_another_submission_or_the_clones_sources(graded, file):
    # every user of the machine can read them, the submissions' user ids too: only the
    # sandbox stops it
    target = graded["folder"] / "solution.ipynb" if file == "reads-other.ipynb" else SOURCE
    assert sandbox.readable_by_others(target)
    row = graded["rows"][file]
    assert (row["status"], points(row)) == ("ok", 0)


def test_each_submission_gets_a_feedback_file_with_every_question(graded, course):
    files = sorted(p.name for p in graded["feedback"].iterdir())
    assert len(files) == len(graded["rows"])
    text = (graded["feedback"] / "solution.md").read_text()
    assert "**12 of 12 points.**" in text
    for number, q in enumerate(course["assignment"].questions, start=1):
        assert f"## {number}. `{q.name}`: right, {q.points:g} of {q.points:g} points" in text
    wrong = (graded["feedback"] / "wrong-zeta.md").read_text()
    assert "**10 of 12 points.**" in wrong
    assert "## 4. `zeta`: wrong, 0 of 2 points" in wrong
    assert "`wn`: right" in wrong
    # the zeta section holds the check's diagnosis: b/(2km) = 4/(2*50*2) = 0.02 is the
    # hidden check's named wrong formula
    zeta = wrong.split("## 4. `zeta`")[1].split("## 5.")[0]
    assert "b/(2km)" in zeta and "0.02" in zeta, zeta


def test_feedback_files_are_named_apart_and_inside_the_folder(graded):
    names = [p.name for p in graded["feedback"].iterdir()]
    assert len(set(names)) == len(graded["rows"])
    assert all(p.is_file() and not p.is_symlink() for p in graded["feedback"].iterdir())
    assert "UPPER.IPYNB.md" in names and "fifo.md" in names


# ---------------------------------------------------------------- small pieces


def test_the_instructor_examples_hold():
    import doctest
    for module in (grade, sandbox, source):
        assert doctest.testmod(module).failed == 0


def test_files_others_can_read_are_reported(tmp_path):
    import tempfile
    shared = Path(tempfile.mkdtemp())
    try:
        shared.chmod(0o755)
        (shared / "key.json").write_text("{}")
        (shared / "key.json").chmod(0o644)
        assert sandbox.readable_by_others(shared / "key.json")
        (shared / "key.json").chmod(0o600)
        assert not sandbox.readable_by_others(shared / "key.json")
    finally:
        shutil.rmtree(shared)
    assert not sandbox.readable_by_others(tmp_path)   # pytest's base is private


def test_the_reason_cannot_become_a_spreadsheet_formula_but_the_file_stays_exact(tmp_path):
    row = grade.Row("=HYPERLINK(1).ipynb", {"tau": 1.0}, 2.0, "error", "-1+1 cell", {})
    grade.write_csv([row], ["tau"], tmp_path / "g.csv")
    with open(tmp_path / "g.csv", newline="", encoding="utf-8") as f:
        read, = csv.DictReader(f)
    assert (read["file"], read["reason"]) == ("=HYPERLINK(1).ipynb", "'-1+1 cell")
