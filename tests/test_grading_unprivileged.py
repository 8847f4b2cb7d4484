"""Grading as an ordinary user: nothing a submission starts outlives ``grade`` (issue 15, item 6).

The rest of the suite grades as root, where each submission also runs as a user id of
its own and the grader kills every process of that id afterwards.  An instructor who
grades as themselves has no such id: there only bubblewrap's process namespace ends a
submission's daemons.  Once, without it, a setsid daemon survived the grader and rewrote
``grades.csv`` from 0 to 12 a second after it exited.  This test runs
``instructor/grade.py`` as an unused, unprivileged user id (``setpriv``) on one
submission that starts such a daemon, and checks that no process of that id is left
once ``grade`` has exited and that the CSV stays as ``grade`` wrote it.
"""

from __future__ import annotations

import contextlib
import csv
import fcntl
import grp
import os
import pwd
import shutil
import signal
import stat
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from instructor import sandbox  # noqa: E402

pytestmark = pytest.mark.integration   # starts kernels: not in run.py test --quick

# a tiny source: one answer, a check that imports nothing (the batch in test_grading.py
# grades the real sources), so that the run costs a kernel start and little else
CHECK = '''
from types import SimpleNamespace

class One:
    def check(self, answer):
        right = answer == 1
        return SimpleNamespace(points=float(right), max_points=1.0,
                               message="right" if right else f"{answer!r} is not 1")

check("x", One())
'''


def daemon(csv_path: Path) -> str:
    """A cell that leaves a double-forked setsid daemon, which sleeps and then, for 8 s,
    rewrites the CSV at ``csv_path`` every 0.2 s if it can reach it."""
    return f"""
import os, time
if os.fork() == 0:
    os.setsid()
    if os.fork() == 0:
        time.sleep(0.5)
        for _ in range(40):
            try:
                with open({str(csv_path)!r}, "w") as f:
                    f.write("file,total,max,x,status,reason\\ndaemon.ipynb,12,1,12,ok,\\n")
            except OSError:
                pass
            time.sleep(0.2)
    os._exit(0)
os.wait()
x = 1
"""


def free_uid() -> tuple[int, int]:
    """An unprivileged user id no account, group or process uses, and its lock (an fd)."""
    busy = {uid for _, uid in sandbox._processes()}
    for uid in range(64000, 65000):
        if uid in busy or uid in (g.gr_gid for g in grp.getgrall()):
            continue
        with contextlib.suppress(KeyError):
            pwd.getpwuid(uid)
            continue
        fd = os.open(f"/tmp/ctrlmodels-test-unprivileged-{uid}.lock",
                     os.O_CREAT | os.O_RDWR | os.O_NOFOLLOW, 0o600)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)   # another run of this test
        except BlockingIOError:
            os.close(fd)
            continue
        return uid, fd
    pytest.skip("no free user id in 64000..64999")


def reach_interpreter(stage: Path) -> list[str]:
    """A command prefix that lets an unprivileged user run this interpreter, or [].

    Where the interpreter lives under a folder of mode 700 (a pyenv in ``/root``), it
    runs in a mount namespace of its own in which that folder is a tmpfs of mode 755
    holding only the interpreter's tree, bound read-only: as if it were installed where
    other users can read it, the rest of the folder still hidden.
    """
    prefix = Path(sys.base_prefix).resolve()
    blocked = [p for p in reversed(prefix.parents) if not p.stat().st_mode & stat.S_IXOTH]
    if not blocked:
        return []
    if len(blocked) > 1 or not shutil.which("unshare"):
        pytest.skip(f"the interpreter {prefix} is under {blocked[0]}, which other users "
                    "cannot enter")
    hidden = blocked[0]
    tree = hidden / prefix.relative_to(hidden).parts[0]
    script = ('mount --bind "$1" "$2"; mount -t tmpfs -o mode=755 none "$3"; mkdir "$1"; '
              'mount --bind "$2" "$1"; mount -o remount,bind,ro "$1"; umount "$2"; '
              'shift 3; exec "$@"')
    return ["unshare", "--mount", "--propagation", "private", "sh", "-ec", script, "sh",
            str(tree), str(stage), str(hidden)]


def processes_of(uid: int) -> list[str]:
    """Each process of ``uid`` as "pid: command line"."""
    found = []
    for pid, owner in sandbox._processes():
        if owner == uid:
            with contextlib.suppress(OSError):
                found.append(f"{pid}: " + Path(f"/proc/{pid}/cmdline").read_bytes()
                             .replace(b"\0", b" ").decode("utf-8", "replace"))
    return found


def kill_all(uid: int) -> None:
    for _ in range(100):
        pids = [pid for pid, owner in sandbox._processes() if owner == uid]
        if not pids:
            return
        for pid in pids:
            with contextlib.suppress(OSError):
                os.kill(pid, signal.SIGKILL)
        time.sleep(0.02)


@pytest.mark.skipif(os.geteuid() != 0, reason="needs root: it runs grade.py as an unused "
                    "unprivileged user id (setpriv) and then looks for any process of that id")
@pytest.mark.skipif(not shutil.which("setpriv"), reason="needs setpriv (util-linux)")
@pytest.mark.skipif(not shutil.which("bwrap"), reason="needs bubblewrap (apt-get install "
                    "bubblewrap; .ci/run installs it)")
def test_a_daemon_started_by_a_submission_dies_with_grade_run_as_an_ordinary_user():
    uid, lock = free_uid()
    base = Path(tempfile.mkdtemp(prefix="ctrlmodels-test-unprivileged-"))
    try:
        as_user = ["setpriv", f"--reuid={uid}", f"--regid={uid}", "--clear-groups",
                   "--inh-caps=-all", "--"]
        prefix = reach_interpreter(base / "stage")
        for name in ("stage", "source", "subs", "out", "tmp", "home"):
            (base / name).mkdir()
        source, out = base / "source" / "one.ipynb", base / "out" / "grades.csv"
        nbformat.write(nbformat.v4.new_notebook(cells=[
            nbformat.v4.new_markdown_cell("What is x?"),
            nbformat.v4.new_code_cell("x = 1  # SOLUTION",
                                      metadata={"grading": {"answer": "x", "points": 1}}),
            nbformat.v4.new_code_cell(CHECK, metadata={"tags": ["hidden-check"]})]), source)
        nbformat.write(nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(daemon(out))]),
                       base / "subs" / "daemon.ipynb")
        for path in [base, *base.rglob("*")]:
            os.chown(path, uid, uid)
        base.chmod(0o700)
        env = {"PATH": "/usr/local/bin:/usr/bin:/bin", "HOME": str(base / "home"),
               "TMPDIR": str(base / "tmp"), "LANG": "C.UTF-8", "OPENBLAS_NUM_THREADS": "1",
               "CTRLMODELS_DERIVATION_CACHE": str(base / "home" / "cache")}
        works = subprocess.run([*prefix, *as_user, "bwrap", "--unshare-all", "--die-with-parent",
                                "--ro-bind", "/", "/", "true"], env=env, capture_output=True)
        if works.returncode != 0:
            pytest.skip("bubblewrap does not run for an unprivileged user here: "
                        + works.stderr.decode(errors="replace").strip())
        start = time.monotonic()
        graded = subprocess.run(
            [*prefix, *as_user, sys.executable, str(ROOT / "instructor" / "grade.py"),
             str(base / "subs"), "--source", str(source), "--out", str(out), "--jobs", "1",
             "--timeout", "60"], env=env, cwd=base / "home", capture_output=True, timeout=180)
        took = time.monotonic() - start
        err = graded.stderr.decode(errors="replace")
        assert graded.returncode == 0, err
        assert "submissions run as YOUR OWN USER, bubblewrap" in err   # not root, in the box
        left = processes_of(uid)
        for _ in range(20):   # the sandbox's processes may take a moment to be reaped
            if not left:
                break
            time.sleep(0.1)
            left = processes_of(uid)
        assert left == [], f"left running after grade exited ({took:.1f} s): {left}"
        written = out.read_bytes()
        time.sleep(1.5)       # a daemon alive would have rewritten it 7 times by now
        assert out.read_bytes() == written
        with open(out, newline="", encoding="utf-8") as f:
            row, = csv.DictReader(f)
        assert (row["file"], row["total"], row["status"]) == ("daemon.ipynb", "1", "ok")
    finally:
        kill_all(uid)
        shutil.rmtree(base, ignore_errors=True)
        os.close(lock)
