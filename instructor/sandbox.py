"""Run one untrusted notebook in a subprocess of its own and collect the answers it defines.

Each submission gets a fresh temporary home directory, its own
unprivileged user id (when the grader runs as root), resource limits, and a
bubblewrap sandbox where ``bwrap`` works.  The subprocess runs
``_runner.py``, which executes the notebook with nbclient and prints, after
every cell, the answer variables that exist so far as a JSON record carrying
a random nonce.  The grader reads those records from a file only it can
open; the hidden checks never enter the subprocess.
"""

from __future__ import annotations

import contextlib
import dataclasses
import errno
import fcntl
import grp
import json
import os
import pwd
import queue
import secrets
import shutil
import signal
import site
import stat
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from ctrlmodels._private import private_folder
from ctrlmodels.exercises._units import UNIT_CACHE_VARIABLE, warm_unit_cache

RUNNER = (Path(__file__).with_name("_runner.py")).read_text(encoding="utf-8")
UNIT_CACHE = ".unit-cache"   # in a run's home: its copy of the grader's pint cache
FIRST_UID = 61000            # per-slot user ids are taken from here up, if no account uses them
MAX_SUBMISSION = 20 * 2**20  # bytes
MAX_OUTPUT = 64 * 2**20      # bytes a submission may write to any one file
NPROC = 256                  # processes and threads of one submission's user
INSTALL_BWRAP = ("install it (Debian/Ubuntu: apt-get install bubblewrap; Fedora: dnf install "
                 "bubblewrap), or pass --unsafe-no-sandbox to run submissions without it, "
                 "where they can read what the grader's user can and use the network")


class SandboxError(RuntimeError):
    """The machine cannot run submissions as configured."""


@dataclasses.dataclass(frozen=True)
class Limits:
    """Resource limits for one submission.

    Parameters
    ----------
    timeout : float
        Wall-clock time for the whole notebook, kernel start included [s], > 0.
    memory : int
        Address-space limit of the runner and of the kernel, each [bytes], > 0.
    cell_timeout : float, optional
        Time one cell may run before the kernel is interrupted [s]; default
        half of ``timeout``.
    """

    timeout: float = 60.0
    memory: int = 2**30
    cell_timeout: float | None = None

    @property
    def per_cell(self) -> int:
        """The per-cell timeout [s], a whole number >= 1."""
        return max(1, round(self.cell_timeout or self.timeout / 2))


@dataclasses.dataclass
class Run:
    """What one submission's run left behind.

    Parameters
    ----------
    answers : dict
        Answer name -> JSON value, the latest value each answer had [-].
    events : list of dict
        The runner's records in order (cell, error, died, stuck, invalid, done) [-].
    timed_out : bool
        Whether the wall-clock limit stopped it [-].
    returncode : int or None
        Exit status of the runner [-].
    stderr : str
        The end of the runner's error output [-].
    seconds : float
        Wall-clock time taken [s].
    """

    answers: dict
    events: list
    timed_out: bool = False
    returncode: int | None = None
    stderr: str = ""
    seconds: float = 0.0


def parse_memory(text: str) -> int:
    """Bytes in ``text`` such as ``"1GB"``, ``"512M"`` or ``"1073741824"``.

    Examples
    --------
    >>> parse_memory("1GB"), parse_memory("512 MB"), parse_memory("2000")
    (1073741824, 536870912, 2000)
    """
    text = text.strip().upper().removesuffix("B").removesuffix("I")
    scale = {"K": 2**10, "M": 2**20, "G": 2**30, "T": 2**40}.get(text[-1:], 1)
    value = float(text[:-1] if scale > 1 else text)
    if not value > 0:
        raise ValueError(f"memory must be > 0 [bytes], got {text!r}")
    return int(value * scale)


def readable_by_others(path: Path) -> bool:
    """Whether a user with no relation to ``path``'s owner can read it (mode bits only)."""
    path = Path(path).resolve()
    if not path.exists() or not path.stat().st_mode & stat.S_IROTH:
        return False
    return all(p.stat().st_mode & stat.S_IXOTH for p in path.parents)


class Sandbox:
    """Where and as whom submissions run; one per grading run.

    The ``bwrap`` on the grader's ``PATH`` is the one probed and run.

    Parameters
    ----------
    jobs : int
        Submissions run at once [-], >= 1; each has a user id of its own.
    use_bwrap : bool, optional
        True: only with bubblewrap (:class:`SandboxError` if it does not work);
        False: never; default: when ``bwrap`` is installed and works.

    Raises
    ------
    SandboxError
        If no setup asked for can run the interpreter with nbclient and ipykernel.
    """

    bwrap_path = "bwrap"   # __init__ sets the one found; a Sandbox made without it uses PATH's

    def __init__(self, jobs: int, use_bwrap: bool | None = None):
        # the grader's pint cache (a folder of pickles of its own), which each run gets a
        # copy of: its kernel builds the unit registry in 0.03 s instead of 0.2 s
        try:
            self.unit_cache = private_folder(UNIT_CACHE_VARIABLE)
        except ValueError as exc:
            raise SandboxError(str(exc)) from None
        self.isolated = os.geteuid() == 0
        self._locks = []
        self.slots: queue.Queue = queue.Queue()
        for uid in (self._claim_ids(jobs) if self.isolated else [None] * jobs):
            self.slots.put(uid)
        self.base = Path(tempfile.mkdtemp(prefix="ctrlmodels-grade-"))
        self.base.chmod(0o711)   # the users may enter their own homes, not list them
        # the bwrap found here is the one probed and run (the runs' PATH is not the grader's)
        found = shutil.which("bwrap")
        self.bwrap_path = found or "bwrap"
        self._probe_error = ""
        if use_bwrap and not found:
            self.close()
            raise SandboxError("bubblewrap (bwrap) is not installed; " + INSTALL_BWRAP)
        wanted = bool(found) if use_bwrap is None else use_bwrap
        tries = [True] if use_bwrap else dict.fromkeys([wanted, False])
        for self.bwrap in tries:   # the first setup that works
            for self.python, self.sites in _interpreters():
                if self._probe():
                    if self.unit_cache is not None:   # for the grader's processes and the runs'
                        warm_unit_cache(self.unit_cache)
                        warm_unit_cache(self.unit_cache, self.python, self.sites,
                                        self.python_version)
                    return
        self.close()
        if use_bwrap:
            said = f": {self._probe_error}" if self._probe_error else ""
            raise SandboxError(
                f"bubblewrap ({self.bwrap_path}) is installed but cannot run a submission "
                f"here (user namespaces disabled, a broken bwrap, or a python the sandbox user "
                f"cannot read){said}; " + INSTALL_BWRAP)
        raise SandboxError(
            f"the unprivileged user cannot run {sys.executable} with nbclient and ipykernel "
            "(is it under a directory of mode 700, such as /root?), nor a system python of "
            "the same version with this environment's packages: install the environment "
            "where other users can read it")

    # ------------------------------------------------------------------ setup

    def describe(self) -> str:
        """One line saying how submissions are isolated."""
        who = "separate unprivileged users" if self.isolated else "YOUR OWN USER"
        box = "bubblewrap (no network, read-only Python, no other files)" if self.bwrap \
            else "no bubblewrap"
        return f"submissions run as {who}, {box}, interpreter {self.python}"

    def _claim_ids(self, n: int) -> list[int]:
        """``n`` user ids no account, group or running process uses, locked for this run."""
        locks = Path(tempfile.gettempdir()) / "ctrlmodels-grade-locks"
        locks.mkdir(mode=0o700, exist_ok=True)
        info = os.lstat(locks)
        if not stat.S_ISDIR(info.st_mode) or info.st_uid != 0 or info.st_mode & 0o077:
            raise SandboxError(f"{locks} must be a directory owned by root with mode 700")
        busy = {uid for _, uid in _processes()}
        ids = []
        for uid in range(FIRST_UID, FIRST_UID + 1000):
            if len(ids) == n:
                return ids
            if uid in busy or _exists(pwd.getpwuid, uid) or _exists(grp.getgrgid, uid):
                continue
            fd = os.open(locks / str(uid), os.O_CREAT | os.O_RDWR | os.O_NOFOLLOW, 0o600)
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                os.close(fd)
                continue
            self._locks.append(fd)
            ids.append(uid)
        raise SandboxError(f"found only {len(ids)} free user ids from {FIRST_UID}")

    def _probe(self) -> bool:
        """Whether the sandbox user can run the interpreter and read nbclient and ipykernel
        with it (finding and reading their first files, not importing them: that took
        0.35 s more per grading run, for the same answer where a folder is closed to the
        user, as a pyenv under /root is)."""
        code = "import site, sys; [site.addsitedir(d) for d in sys.argv[1:]]; " \
               "from importlib.util import find_spec; [open(find_spec(n).origin, 'rb').close() " \
               "for n in ('nbclient', 'ipykernel', 'jupyter_client', 'zmq')]; " \
               "import platform; print(platform.python_version())"
        home = Path(tempfile.mkdtemp(dir=self.base))
        uid = self.slots.queue[0]
        try:
            if uid is not None:
                os.chown(home, uid, uid)
            result = subprocess.run(
                [*self._wrap(home), self.python, "-I", "-c", code, *self.sites],
                cwd=home, env=self._env(home), capture_output=True, timeout=120,
                **self._user(uid))
            if result.returncode != 0 and self.bwrap:
                said = result.stderr.decode("utf-8", "replace").strip().splitlines()[-1:]
                self._probe_error = (said[0][:200] if said else
                                     f"{self.bwrap_path} exited with status {result.returncode}")
            self.python_version = result.stdout.decode("ascii", "replace").strip()
            return result.returncode == 0
        except (OSError, subprocess.SubprocessError) as exc:
            self._probe_error = f"{type(exc).__name__}: {exc}"[:200]
            return False
        finally:
            shutil.rmtree(home, ignore_errors=True)

    def close(self) -> None:
        """Remove the temporary directories and release the user ids."""
        shutil.rmtree(self.base, ignore_errors=True)
        for fd in self._locks:
            os.close(fd)
        self._locks = []

    def __enter__(self) -> Sandbox:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # ------------------------------------------------------------------ one run

    def _user(self, uid: int | None) -> dict:
        if uid is None:
            return {"start_new_session": True}
        return {"user": uid, "group": uid, "extra_groups": [], "umask": 0o077,
                "start_new_session": True}

    def _env(self, home: Path) -> dict:
        bin_dir = os.path.dirname(self.python)
        return {"PATH": f"{bin_dir}:/usr/local/bin:/usr/bin:/bin", "HOME": str(home),
                "TMPDIR": str(home), "LANG": "C.UTF-8", "MPLBACKEND": "agg",
                "MPLCONFIGDIR": str(home / ".matplotlib"), "IPYTHONDIR": str(home / ".ipython"),
                "JUPYTER_DATA_DIR": str(home / ".jupyter-data"),
                "JUPYTER_CONFIG_DIR": str(home / ".jupyter"),
                "JUPYTER_RUNTIME_DIR": str(home / ".jupyter-runtime"),
                "JUPYTER_PLATFORM_DIRS": "1", "PYDEVD_DISABLE_FILE_VALIDATION": "1",
                "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1",
                "MALLOC_ARENA_MAX": "2",
                **({UNIT_CACHE_VARIABLE: str(home / UNIT_CACHE)}
                   if (home / UNIT_CACHE).is_dir() else {})}

    def _wrap(self, home: Path) -> list[str]:
        """The bubblewrap command line that runs a program with only ``home`` writable."""
        if not self.bwrap:
            return []
        args = [self.bwrap_path, "--unshare-all", "--die-with-parent", "--new-session",
                "--hostname", "submission", "--proc", "/proc", "--dev", "/dev",
                "--tmpfs", "/dev/shm", "--tmpfs", "/tmp", "--tmpfs", "/var/tmp"]
        for top in ("/usr", "/bin", "/sbin", "/lib", "/lib32", "/lib64",
                    "/etc/ld.so.cache", "/etc/fonts", "/etc/localtime"):
            if os.path.islink(top):
                args += ["--symlink", os.readlink(top), top]
            elif os.path.exists(top):
                args += ["--ro-bind", top, top]
        import ctrlmodels   # its source directory (an editable install points outside the venv)
        # of the environment only what Python needs: not its caches (.venv/pycache holds
        # compiled copies of the whole clone, instructor/ included)
        trees = {os.path.dirname(ctrlmodels.__file__), *self.sites}
        if self.python == sys.executable:
            trees |= {os.path.join(sys.prefix, p) for p in ("bin", "lib", "lib64", "pyvenv.cfg")}
            trees.add(sys.base_prefix)
        for tree in sorted(trees):
            if tree.startswith("/usr/") or not os.path.lexists(tree):
                continue
            if os.path.islink(tree):
                args += ["--symlink", os.readlink(tree), tree]
            else:
                args += ["--ro-bind", tree, tree]
        return [*args, "--bind", str(home), str(home), "--chdir", str(home), "--"]

    def run(self, notebook: Path, names: list[str], limits: Limits) -> Run:
        """Execute ``notebook`` under ``limits`` and return the answers it defined.

        Parameters
        ----------
        notebook : pathlib.Path
            The submitted file; only the grader opens it, and copies it into the sandbox.
        names : list of str
            Answer variables to report after every cell [-].
        limits : Limits
            Time and memory limits.

        Returns
        -------
        Run
            Answers and events; never raises for anything the submission does.
        """
        uid = self.slots.get()
        private = Path(tempfile.mkdtemp(dir=self.base))   # mode 700, the grader's own
        home = Path(tempfile.mkdtemp(dir=self.base))
        nonce = secrets.token_hex(16)
        start = time.monotonic()
        try:
            problem = _copy_submission(notebook, home / "submission.ipynb")
            if problem:
                return Run({}, [{"event": "invalid", "reason": problem}])
            if self.unit_cache is not None:   # a copy: what the run does to it, it does to itself
                shutil.copytree(self.unit_cache, home / UNIT_CACHE)
            if uid is not None:
                for path in (home, *home.rglob("*")):
                    os.chown(path, uid, uid, follow_symlinks=False)
            config = {"nonce": nonce, "names": names, "cell_timeout": limits.per_cell,
                      "memory": limits.memory, "max_file": MAX_OUTPUT, "python": self.python,
                      "sites": self.sites, "nproc": NPROC if uid is not None else None}
            with open(private / "out", "wb") as out, open(private / "err", "wb") as err:
                proc = subprocess.Popen(
                    [*self._wrap(home), self.python, "-I", "-c", RUNNER],
                    stdin=subprocess.PIPE, stdout=out, stderr=err, cwd=home,
                    env=self._env(home), **self._user(uid))
                with contextlib.suppress(OSError):
                    proc.stdin.write(json.dumps(config).encode() + b"\n")
                    proc.stdin.close()
                timed_out = False
                try:
                    proc.wait(timeout=limits.timeout)
                except subprocess.TimeoutExpired:
                    timed_out = True
                _kill(proc, uid, [] if self.bwrap else _read_events(private / "out", nonce))
                events = _read_events(private / "out", nonce)
            answers = {}
            for event in events:
                if event.get("event") == "answers" and isinstance(event.get("answers"), dict):
                    answers.update({k: v for k, v in event["answers"].items() if k in names})
            stderr = (private / "err").read_bytes()[-2000:].decode("utf-8", "replace")
            return Run(answers, events, timed_out, proc.returncode, stderr,
                       time.monotonic() - start)
        finally:
            shutil.rmtree(private, ignore_errors=True)
            shutil.rmtree(home, ignore_errors=True)
            self.slots.put(uid)


def _interpreters():
    """(python, site dirs to add) to try: this one, then a system python of the same version.

    The second serves where this interpreter lives somewhere the unprivileged
    user cannot enter (a pyenv under /root, mode 700): it runs with this
    environment's site-packages added.
    """
    yield sys.executable, []
    name = f"python{sys.version_info.major}.{sys.version_info.minor}"
    other = shutil.which(name, path="/usr/local/bin:/usr/bin:/bin")
    if other and os.path.realpath(other) != os.path.realpath(sys.executable):
        yield other, site.getsitepackages()


def _exists(lookup, ident: int) -> bool:
    try:
        lookup(ident)
    except KeyError:
        return False
    return True


KINDS = {stat.S_IFDIR: "a folder", stat.S_IFIFO: "a FIFO (named pipe)",
         stat.S_IFSOCK: "a socket", stat.S_IFCHR: "a character device",
         stat.S_IFBLK: "a block device", stat.S_IFLNK: "a symbolic link"}


def _copy_submission(source: Path, target: Path) -> str | None:
    """Copy a regular file of bounded size (never through a symlink); a problem, or None.

    The file is opened without following a symlink and without blocking (a
    FIFO would wait for a writer forever), and refused unless it is a regular file.
    """
    try:
        fd = os.open(source, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK | os.O_NOCTTY)
    except OSError as exc:
        if exc.errno == errno.ELOOP:
            return "not a regular file but a symbolic link"
        return f"cannot open the file ({exc.strerror})"
    info = os.fstat(fd)
    if not stat.S_ISREG(info.st_mode):   # before fdopen, which refuses a folder with an error
        os.close(fd)
        return f"not a regular file but {KINDS.get(stat.S_IFMT(info.st_mode), 'of a kind unknown')}"
    os.set_blocking(fd, True)
    with os.fdopen(fd, "rb") as f:
        if info.st_size > MAX_SUBMISSION:
            return f"larger than {MAX_SUBMISSION // 2**20} MB"
        target.write_bytes(f.read(MAX_SUBMISSION + 1))
    return None


_INT, _STR, _DICT = (int,), (str,), (dict,)
# each record's fields and their types; a record with another field, a field missing
# or of another type is not one the runner writes, and is dropped
SCHEMA = {"kernel": {"pid": (int, type(None))}, "cell": {"index": _INT},
          "error": {"index": _INT, "ename": _STR, "evalue": _STR},
          "answers": {"index": _INT, "answers": _DICT}, "died": {"index": _INT},
          "stuck": {"index": _INT}, "invalid": {"reason": _STR}, "done": {}}


def valid_record(record, nonce: str) -> bool:
    """Whether ``record`` is one the runner writes: the nonce, a known event, typed fields.

    Examples
    --------
    >>> valid_record({"nonce": "n", "event": "cell", "index": 3}, "n")
    True
    >>> valid_record({"nonce": "n", "event": "error", "index": "boom"}, "n")
    False
    """
    if not isinstance(record, dict) or record.get("nonce") != nonce:
        return False
    fields = SCHEMA.get(record.get("event")) if isinstance(record.get("event"), str) else None
    if fields is None or set(record) != {"nonce", "event", *fields}:
        return False
    for name, types in fields.items():
        value = record[name]
        if isinstance(value, bool) or not isinstance(value, types):
            return False
        if types is _INT and not 0 <= value < 10**9:
            return False
    if record["event"] == "answers":
        return all(isinstance(k, str) for k in record["answers"])
    return True


def _read_events(path: Path, nonce: str) -> list[dict]:
    """The runner's JSON records that carry ``nonce`` and pass :func:`valid_record`."""
    events = []
    with open(path, "rb") as f:
        for line in f:
            if len(line) > 4 * 2**20 or nonce.encode() not in line:
                continue
            try:
                record = json.loads(line)
            except (ValueError, RecursionError):
                continue
            if valid_record(record, nonce):
                events.append(record)
    return events


def _processes():
    """(pid, real uid) of every process on the machine that is not a zombie."""
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:   # bytes: a process may name itself anything, b"\xff\xfe" included
            status = Path("/proc", entry, "status").read_bytes()
        except OSError:
            continue
        state = uid = None
        for line in status.splitlines():
            if line.startswith(b"State:"):
                state = line[6:].strip()
            elif line.startswith(b"Uid:"):
                with contextlib.suppress(ValueError, IndexError):
                    uid = int(line[4:].split()[0])
        if uid is not None and not (state or b"").startswith(b"Z"):
            yield int(entry), uid


def _kill(proc: subprocess.Popen, uid: int | None, events: list[dict]) -> None:
    """Stop the runner, its kernel and anything they left running."""
    with contextlib.suppress(ProcessLookupError, PermissionError):
        os.killpg(proc.pid, signal.SIGKILL)
    if uid is None:   # no user of its own: the kernel's session is all we can name
        # (under bubblewrap there is no need: its pid namespace dies with the runner)
        for event in events:
            if event.get("event") == "kernel" and isinstance(event.get("pid"), int) \
                    and event["pid"] > 1 and event["pid"] != os.getpgrp():
                with contextlib.suppress(ProcessLookupError, PermissionError):
                    os.killpg(event["pid"], signal.SIGKILL)
    else:             # the user id is this submission's alone: stop every process it owns
        for _ in range(100):
            pids = [pid for pid, owner in _processes() if owner == uid]
            if not pids:
                break
            for pid in pids:
                with contextlib.suppress(ProcessLookupError, PermissionError):
                    os.kill(pid, signal.SIGKILL)
            time.sleep(0.02)
    proc.wait()
