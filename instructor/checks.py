"""Run the hidden checks outside the grader: one process for them, a fork of it per answer.

A check is the instructor's code, but it works on the student's answer, and
sympy can take unbounded time and memory on an expression such as
``((s+b)**20+(s+k)**20+(m+s)**20)**20``.  So the grader never calls a check
itself.  :class:`Checker` starts one Python process (``serve``) that loads
the assignment source; for every answer that process forks a child, which
sets its own limits (address space: what it has plus ``memory``; CPU
seconds) and runs the check.  The server kills the child with SIGKILL when
it runs past ``seconds``; the grader kills the server when it does not
answer in time, and starts a new one for the next answer.  Only a fraction
of the points and a message come back, as one JSON line each way.
"""

from __future__ import annotations

import contextlib
import ctypes
import json
import math
import os
import resource
import select
import signal
import subprocess
import sys
import time
from pathlib import Path

CHECK_SECONDS = 10.0        # longest one hidden check may take on one answer [s]
CHECK_MEMORY = 2**30        # address space a check may add to what the server has [bytes]
START_SECONDS = 180.0       # for the server to import ctrlmodels and load the source [s]
REPLY_MARGIN = 30.0         # beyond ``seconds``, for the server's own reply to a check [s]
MAX_MESSAGE = 2000          # characters of a check's message kept
ROOT = Path(__file__).resolve().parents[1]
PR_SET_PDEATHSIG = 1


class Checker:
    """The hidden checks of one assignment source, run in a process of their own.

    Parameters
    ----------
    source : pathlib.Path
        The assignment source notebook (its hidden-check cells are loaded there).
    seconds : float, optional
        Wall-clock (and CPU) time one check may take on one answer [s], > 0.
    memory : int, optional
        Address space one check may add to the server's [bytes], > 0.
    """

    def __init__(self, source: Path, seconds: float = CHECK_SECONDS,
                 memory: int = CHECK_MEMORY):
        if not seconds > 0 or not memory > 0:
            raise ValueError(f"seconds and memory must be > 0, got {seconds!r} s, "
                             f"{memory!r} bytes")
        self.source, self.seconds, self.memory = Path(source).resolve(), seconds, memory
        self._proc: subprocess.Popen | None = None
        self._buffer = b""
        self._ready = False

    def _start(self) -> None:
        env = {**os.environ, "PYTHONPATH": str(ROOT), "OPENBLAS_NUM_THREADS": "1",
               "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "MPLBACKEND": "agg"}
        self._proc = subprocess.Popen(
            [sys.executable, "-c", "from instructor.checks import serve; serve()",
             str(self.source), repr(self.seconds), str(self.memory)],
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, env=env, cwd=ROOT)
        self._buffer, self._ready = b"", False

    def start(self) -> Checker:
        """Start the server now (it loads the source while submissions run); returns self."""
        if self._proc is None or self._proc.poll() is not None:
            self._start()
        return self

    def _readline(self, deadline: float) -> bytes | None:
        fd = self._proc.stdout.fileno()
        while b"\n" not in self._buffer:
            left = deadline - time.monotonic()
            if left <= 0 or not select.select([fd], [], [], left)[0]:
                return None
            chunk = os.read(fd, 65536)
            if not chunk:
                return None
            self._buffer += chunk
        line, self._buffer = self._buffer.split(b"\n", 1)
        return line

    def check(self, name: str, answer) -> tuple[float | None, str]:
        """Check ``answer`` (a JSON value from the runner) against the question ``name``.

        Returns
        -------
        fraction : float or None
            Share of the question's points earned, 0 to 1; None if the check
            did not give one (it timed out, ran out of memory or broke).
        message : str
            The check's feedback, or what stopped it.
        """
        self.start()
        if not self._ready:
            line = self._readline(time.monotonic() + START_SECONDS)
            if line != b"ready":
                self.close()
                return None, "the hidden checks could not be loaded: " + (
                    "no answer in time" if line is None else line.decode("utf-8", "replace"))
            self._ready = True
        try:
            self._proc.stdin.write(json.dumps({"name": name, "answer": answer}).encode() + b"\n")
            self._proc.stdin.flush()
        except (OSError, ValueError):
            self.close()
            return None, "the check process stopped before this answer"
        line = self._readline(time.monotonic() + self.seconds + REPLY_MARGIN)
        reply = _parse(line)
        if reply is None:   # the server itself is stuck or gone: kill it, a new one next time
            self.close()
            return None, f"the check gave no result within {self.seconds:g} s; 0 points"
        return reply

    def close(self) -> None:
        """Kill the server (and through it nothing else: each child is its own)."""
        if self._proc is not None:
            with contextlib.suppress(ProcessLookupError):
                self._proc.kill()
            self._proc.wait()
            for stream in (self._proc.stdin, self._proc.stdout):
                with contextlib.suppress(OSError):
                    stream.close()
        self._proc, self._ready = None, False

    def __enter__(self) -> Checker:
        return self.start()

    def __exit__(self, *exc) -> None:
        self.close()


def _parse(line: bytes | None) -> tuple[float | None, str] | None:
    """A server reply as (fraction or None, message); None if it is not one."""
    try:
        reply = json.loads(line)
    except (TypeError, ValueError):
        return None
    if not isinstance(reply, dict) or not isinstance(reply.get("message"), str):
        return None
    fraction = reply.get("fraction")
    if fraction is not None and (isinstance(fraction, bool)
                                 or not isinstance(fraction, (int, float))
                                 or not 0 <= fraction <= 1):
        fraction = None
    return fraction, reply["message"][:MAX_MESSAGE]


# ---------------------------------------------------------------- the server side


def serve() -> None:
    """The server: ``argv`` is source, seconds, memory; requests on stdin, replies on stdout."""
    source, seconds, memory = Path(sys.argv[1]), float(sys.argv[2]), int(sys.argv[3])
    out = os.fdopen(os.dup(1), "w", buffering=1)
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)   # whatever a check prints must not mix with the replies
    from instructor.grade import Unsupported, decode
    from instructor.source import load
    try:
        questions = {q.name: q for q in load(source).questions}
    except Exception as exc:
        print(f"{type(exc).__name__}: {exc}"[:MAX_MESSAGE], file=out)
        return
    print("ready", file=out)
    for line in sys.stdin:
        try:
            request = json.loads(line)
            question = questions[request["name"]]
        except (ValueError, KeyError, TypeError):
            print(json.dumps({"fraction": None, "message": "not a request"}), file=out)
            continue
        answer = decode(request.get("answer"))
        if isinstance(answer, Unsupported):
            reply = {"fraction": None,
                     "message": f"an answer of type {answer.kind} cannot be graded"}
        else:
            reply = _fork_check(question.check, answer, seconds, memory)
        print(json.dumps(reply), file=out)


def _address_space() -> int:
    """This process's virtual memory size [bytes]."""
    with open("/proc/self/status", "rb") as f:
        for line in f:
            if line.startswith(b"VmSize:"):
                return int(line.split()[1]) * 1024
    return 0


def _fork_check(check, answer, seconds: float, memory: int) -> dict:
    """Run ``check.check(answer)`` in a forked child under limits; its fraction and message."""
    read, write = os.pipe()
    pid = os.fork()
    if pid == 0:   # the child: limits first, then the check, then out without cleanup
        try:
            os.close(read)
            with contextlib.suppress(OSError, AttributeError):   # die with the server
                ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGKILL)
            limit = _address_space() + memory
            resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
            cpu = math.ceil(seconds) + 1
            resource.setrlimit(resource.RLIMIT_CPU, (cpu, cpu + 1))
            resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
            signal.signal(signal.SIGXCPU, signal.SIG_DFL)
            feedback = check.check(answer)
            fraction = float(feedback.points) / float(feedback.max_points)
            if not 0 <= fraction <= 1:
                fraction = 0.0
            reply = {"fraction": fraction, "message": str(feedback.message)[:MAX_MESSAGE]}
        except MemoryError:
            reply = {"fraction": None, "message": "the check ran out of memory on this answer; "
                                                  "0 points"}
        except BaseException as exc:   # a check that breaks on an odd answer gives no points
            reply = {"fraction": None, "message": "the check failed on this answer "
                     f"({type(exc).__name__}: {str(exc)[:300]})"}
        with contextlib.suppress(BaseException):
            os.write(write, json.dumps(reply).encode())
        os._exit(0)
    os.close(write)
    deadline = time.monotonic() + seconds
    data, timed_out = b"", False
    while True:
        left = deadline - time.monotonic()
        if left <= 0 or not select.select([read], [], [], left)[0]:
            timed_out = True
            break
        chunk = os.read(read, 65536)
        if not chunk:
            break
        data += chunk
    if timed_out:
        with contextlib.suppress(ProcessLookupError):
            os.kill(pid, signal.SIGKILL)
    os.close(read)
    _, status = os.waitpid(pid, 0)
    if timed_out:
        return {"fraction": None,
                "message": f"the check took longer than {seconds:g} s on this answer and was "
                           "stopped; 0 points"}
    reply = _parse(data)
    if reply is None:
        how = f"signal {os.WTERMSIG(status)}" if os.WIFSIGNALED(status) else "no result"
        if os.WIFSIGNALED(status) and os.WTERMSIG(status) in (signal.SIGXCPU, signal.SIGKILL):
            how = "its CPU time limit"
        return {"fraction": None, "message": f"the check stopped on this answer ({how}); "
                                             "0 points"}
    return {"fraction": reply[0], "message": reply[1]}
