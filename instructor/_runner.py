"""Run one submitted notebook and report the answer variables it defines, cell by cell.

This file is not imported by the grader: ``grade.py`` reads its text and
starts it with ``python -I -c`` as the unprivileged user, in the
submission's own temporary directory (and inside bubblewrap where
available), so it never needs to read anything in ``instructor/``.  It is
untrusted in the same way as the kernel it starts: everything it prints is
checked by the grader.

It reads one JSON line from stdin (``nonce``, ``names``, ``cell_timeout``,
``memory``, ``nproc``) and writes JSON lines to stdout, each carrying the
nonce: ``kernel`` (its pid), ``cell`` (about to run cell i), ``error``,
``answers`` (the answer variables that exist after cell i), ``died``,
``stuck``, ``invalid``, ``done``.  The hidden checks never come here.
"""

import ctypes
import json
import os
import resource
import subprocess
import sys
import time

MIME = "application/vnd.ctrlmodels.answers+json"
EXTRACT_TIMEOUT = 10   # seconds for the record after a cell
PR_SET_DUMPABLE = 4

# Run in the kernel after every cell: publish the answer variables as JSON-safe values.
# pint quantities become "magnitude unit", sympy objects str(); anything else is named.
EXTRACT = r'''
def _ctrlmodels_record(names, nonce):
    import math
    def enc(v, depth=0):
        mod = type(v).__module__.split(".")[0]
        if v is None or isinstance(v, bool):
            return v
        if isinstance(v, str):
            return str.__str__(v)[:10000]
        if isinstance(v, int):
            return int(v) if abs(v) < 2**53 else float(v)
        if isinstance(v, float):
            return float(v) if math.isfinite(v) else {"float": repr(float(v))}
        if isinstance(v, complex):
            return {"complex": [enc(v.real), enc(v.imag)]}
        if mod == "pint" and hasattr(v, "units") and hasattr(v, "magnitude"):
            return f"{float(v.magnitude)!r} {v.units:~}"
        if mod == "sympy":
            return str(v)[:10000]
        if mod == "numpy" and hasattr(v, "tolist") and getattr(v, "size", 0) <= 1000:
            return enc(v.tolist(), depth)
        if isinstance(v, (list, tuple)) and len(v) <= 1000 and depth < 3:
            return [enc(x, depth + 1) for x in v]
        return {"unsupported": type(v).__name__[:100]}
    found = {}
    for name in names:
        if name in globals() and globals()[name] is not Ellipsis:
            try:
                found[name] = enc(globals()[name])
            except Exception as exc:
                found[name] = {"unsupported": type(exc).__name__}
    __import__("IPython.display").display.publish_display_data(
        {__MIME__: {"nonce": nonce, "answers": found}})
_ctrlmodels_record(__NAMES__, __NONCE__)
del _ctrlmodels_record
'''


def main():
    config = json.loads(sys.stdin.readline())
    nonce = config["nonce"]

    def emit(event, **fields):
        print(json.dumps({"nonce": nonce, "event": event, **fields}), flush=True)

    # not dumpable: the kernel (same user, started by us) may no longer ptrace this process,
    # read /proc/<runner>/mem or take our stdout with pidfd_getfd to write records into it
    ctypes.CDLL(None, use_errno=True).prctl(PR_SET_DUMPABLE, 0, 0, 0, 0)
    memory = config["memory"]
    resource.setrlimit(resource.RLIMIT_AS, (memory, memory))
    resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
    resource.setrlimit(resource.RLIMIT_FSIZE, (config["max_file"], config["max_file"]))
    if config.get("nproc"):
        resource.setrlimit(resource.RLIMIT_NPROC, (config["nproc"], config["nproc"]))

    import site
    for directory in config["sites"]:   # the project's packages, for a system interpreter
        site.addsitedir(directory)

    import nbformat
    from jupyter_client.manager import AsyncKernelManager
    from nbclient import NotebookClient
    from nbclient.exceptions import DeadKernelError

    try:
        with open("submission.ipynb", encoding="utf-8") as f:
            text = f.read()
        if not text.strip():
            return emit("invalid", reason="empty file")
        nb = nbformat.reads(text, as_version=4)
        sources = [(i, c.source if isinstance(c.source, str) else "".join(c.source))
                   for i, c in enumerate(nb.cells) if c.get("cell_type") == "code"]
    except Exception as exc:   # not JSON, not a notebook, not UTF-8, ...
        return emit("invalid", reason=f"not a readable notebook ({type(exc).__name__}: "
                                      f"{str(exc)[:200]})")

    extract = EXTRACT.replace("__MIME__", repr(MIME)).replace("__NONCE__", repr(nonce)) \
                     .replace("__NAMES__", repr(config["names"]))
    spec = os.path.join(os.environ["JUPYTER_DATA_DIR"], "kernels", "graded")
    os.makedirs(spec)
    boot = (f"import site, sys; [site.addsitedir(d) for d in {config['sites']!r}]; "
            "del sys.path[0]; from ipykernel.kernelapp import launch_new_instance; "
            "launch_new_instance()")
    with open(os.path.join(spec, "kernel.json"), "w") as f:
        json.dump({"argv": [config["python"], "-c", boot, "-f", "{connection_file}"],
                   "display_name": "graded", "language": "python"}, f)
    work = nbformat.v4.new_notebook()
    km = AsyncKernelManager(kernel_name="graded", transport="ipc",
                            ip=os.path.join(os.getcwd(), "kernel"))
    cell_timeout = config["cell_timeout"]
    client = NotebookClient(
        work, km=km, allow_errors=True, interrupt_on_timeout=True, startup_timeout=60,
        shutdown_kernel="immediate",
        timeout_func=lambda cell: EXTRACT_TIMEOUT if cell.metadata.get("extract") else cell_timeout,
        error_on_timeout={"ename": "CellTimeout", "evalue": f"still running after "
                          f"{cell_timeout} s, interrupted", "traceback": []})

    def run(source, extracting=False):
        cell = nbformat.v4.new_code_cell(source, metadata={"extract": extracting})
        work.cells.append(cell)
        client.execute_cell(cell, len(work.cells) - 1, store_history=not extracting)
        return cell.outputs

    with client.setup_kernel(stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL, cwd=os.getcwd()):
        emit("kernel", pid=getattr(km.provisioner, "pid", None))
        for index, source in sources:
            emit("cell", index=index)
            started = time.monotonic()
            try:
                outputs = run(source)
            except DeadKernelError:
                return emit("died", index=index)
            except Exception as exc:   # output nbclient cannot follow (a stale display id, ...)
                outputs = [{"output_type": "error", "ename": type(exc).__name__, "evalue": ""}]
            errors = [o for o in outputs if o.get("output_type") == "error"]
            if time.monotonic() - started >= cell_timeout:
                emit("error", index=index, ename="Timeout",
                     evalue=f"ran past {cell_timeout} s and was interrupted")
            elif errors:
                emit("error", index=index, ename=str(errors[0].get("ename"))[:100],
                     evalue=str(errors[0].get("evalue"))[:300])
            try:
                outputs = run(extract, extracting=True)
            except DeadKernelError:
                return emit("died", index=index)
            except Exception:
                outputs = []
            if any(o.output_type == "error" and o.ename == "CellTimeout" for o in outputs):
                return emit("stuck", index=index)   # the kernel no longer answers
            records = [o.data[MIME] for o in outputs if o.output_type == "display_data"
                       and isinstance(o.get("data", {}).get(MIME), dict)
                       and o.data[MIME].get("nonce") == nonce]
            if records:
                emit("answers", index=index, answers=records[-1].get("answers", {}))
            work.cells[-2:] = []   # keep memory flat over long notebooks
    emit("done")


if __name__ == "__main__":
    main()
