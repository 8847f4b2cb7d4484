"""Reading an assignment source notebook: questions, solutions, hidden checks.

A source notebook (``instructor/sources/NN-name.ipynb``) holds

- question cells (markdown);
- answer cells (code) whose metadata ``{"grading": {"answer": "tau", "points": 2}}``
  names the answer variable and its points, with the solution between
  ``# BEGIN SOLUTION`` and ``# END SOLUTION`` (or on a line ending in
  ``# SOLUTION``), as in otter-grader;
- hidden-check cells (code, tagged ``hidden-check``) that call
  ``check("tau", Numeric(RCCircuit(R=10e3, C=0.1e-6).tau, "s"))`` once per
  answer.  They are Python run by the grader, never by a student's kernel.

Everything else (given data, public self-check cells) goes to students as is.
"""

from __future__ import annotations

import dataclasses
import math
import re
from pathlib import Path

import nbformat

HIDDEN = "hidden-check"
_BEGIN = re.compile(r"^(\s*)#\s*BEGIN SOLUTION\s*$")
_END = re.compile(r"^\s*#\s*END SOLUTION\s*$")
_INLINE = re.compile(r"^(\s*)([A-Za-z_]\w*)\s*=[^=].*#\s*SOLUTION\s*$")
_MARKERS = re.compile(r"#\s*(BEGIN SOLUTION|END SOLUTION|SOLUTION\s*$)", re.M)
PLACEHOLDER = "...  # your answer"


class SourceError(ValueError):
    """A source notebook that does not define a gradable assignment."""


@dataclasses.dataclass(frozen=True)
class Question:
    """One graded answer.

    Parameters
    ----------
    name : str
        The answer variable, e.g. ``"tau"`` [-].
    points : float
        Points it is worth [points], > 0.
    prompt : str
        The question's markdown (the nearest markdown cell above the answer cell) [-].
    check : object
        What grades it: anything with ``check(answer) -> Feedback``, normally a
        ``ctrlmodels.exercises`` Numeric, Symbolic or Choice [-].
    """

    name: str
    points: float
    prompt: str
    check: object

    @property
    def key_text(self) -> str:
        """The expected answer as text, for the instructor's key."""
        checker = getattr(self.check, "checker", self.check)   # an Exercise wraps its check
        text = getattr(checker, "key_text", None)
        return str(text if text is not None else getattr(checker, "key", "?"))


@dataclasses.dataclass(frozen=True)
class Assignment:
    """A source notebook read and its hidden checks built.

    Parameters
    ----------
    path : pathlib.Path
        The source notebook.
    notebook : nbformat.NotebookNode
        Its content [-].
    questions : tuple of Question
        The graded answers, in notebook order [-].
    """

    path: Path
    notebook: nbformat.NotebookNode
    questions: tuple[Question, ...]

    @property
    def names(self) -> list[str]:
        """The answer variables, in order."""
        return [q.name for q in self.questions]

    @property
    def max_points(self) -> float:
        """Points the whole assignment is worth [points]."""
        return sum(q.points for q in self.questions)

    def key(self) -> dict:
        """The instructor's answer key: questions, answer variables, points, key values."""
        return {"assignment": self.path.stem, "max_points": self.max_points,
                "questions": [{"answer": q.name, "points": q.points,
                               "check": type(getattr(q.check, "checker", q.check)).__name__,
                               "key": q.key_text, "question": q.prompt}
                              for q in self.questions]}


def load(path: Path) -> Assignment:
    """Read a source notebook and run its hidden-check cells (in this, the grader's, process).

    Raises
    ------
    SourceError
        If an answer has no check or two, a check names no answer, points are
        not positive, or solution markers do not pair up.
    """
    path = Path(path)
    nb = nbformat.read(path, as_version=4)
    answers, prompt = {}, ""
    for number, cell in enumerate(nb.cells, start=1):
        if cell.cell_type == "markdown":
            prompt = cell.source.strip()
        meta = cell.metadata.get("grading")
        if cell.cell_type == "code" and meta:
            name, points = meta.get("answer"), meta.get("points")
            if not isinstance(name, str) or not name.isidentifier() or name in answers:
                raise SourceError(f"cell {number}: grading.answer must be a new variable name, "
                                  f"got {name!r}")
            if isinstance(points, bool) or not isinstance(points, (int, float)) \
                    or not math.isfinite(points) or points <= 0:
                raise SourceError(f"cell {number}: grading.points must be > 0, got {points!r}")
            strip_solutions(cell.source, [name])   # raises on unpaired markers
            answers[name] = (float(points), prompt)

    checks = {}

    def check(name: str, exercise, points: float | None = None) -> None:
        """Register ``exercise`` as the check of the answer variable ``name``."""
        if name not in answers:
            raise SourceError(f"check({name!r}, ...): no answer cell has grading.answer = "
                              f"{name!r}; answers are {', '.join(answers) or 'none'}")
        if name in checks:
            raise SourceError(f"check({name!r}, ...) appears twice")
        if points is not None and points != answers[name][0]:
            raise SourceError(f"check({name!r}, points={points}) disagrees with the answer "
                              f"cell's grading.points = {answers[name][0]:g}")
        if not callable(getattr(exercise, "check", None)):
            raise SourceError(f"check({name!r}, ...): {exercise!r} has no check(answer) method")
        checks[name] = exercise

    namespace = {"check": check, "__name__": "hidden_checks"}
    for number, cell in enumerate(nb.cells, start=1):
        if is_hidden(cell):
            exec(compile(cell.source, f"{path.name}, cell {number}", "exec"), namespace)
    missing = [name for name in answers if name not in checks]
    if missing:
        raise SourceError(f"no hidden check for: {', '.join(missing)}")
    if not answers:
        raise SourceError(f"{path.name} has no answer cells (metadata grading.answer)")
    questions = tuple(Question(n, p, text, checks[n]) for n, (p, text) in answers.items())
    return Assignment(path, nb, questions)


def is_hidden(cell) -> bool:
    """Whether ``cell`` is a hidden-check cell."""
    return cell.cell_type == "code" and HIDDEN in cell.metadata.get("tags", [])


def strip_solutions(source: str, names: list[str]) -> str:
    """``source`` with every solution replaced by a placeholder.

    A block between ``# BEGIN SOLUTION`` and ``# END SOLUTION`` becomes one
    ``name = ...  # your answer`` line per answer variable it assigns (or a
    bare ``...  # your answer``); a line ``name = value  # SOLUTION`` becomes
    ``name = ...  # your answer``.

    Examples
    --------
    >>> print(strip_solutions("R = 10e3\\n# BEGIN SOLUTION\\ntau = R * C\\n# END SOLUTION",
    ...                       ["tau"]))
    R = 10e3
    tau = ...  # your answer
    """
    out, block, indent = [], None, ""
    for line in source.splitlines():
        if match := _BEGIN.match(line):
            if block is not None:
                raise SourceError("BEGIN SOLUTION inside a solution block")
            block, indent = [], match.group(1)
        elif _END.match(line):
            if block is None:
                raise SourceError("END SOLUTION without BEGIN SOLUTION")
            assigned = [n for n in names
                        if any(re.match(rf"\s*{n}\s*=[^=]", b) for b in block)]
            out += [f"{indent}{n} = {PLACEHOLDER}" for n in assigned] or [indent + PLACEHOLDER]
            block = None
        elif block is not None:
            block.append(line)
        elif match := _INLINE.match(line):
            out.append(f"{match.group(1)}{match.group(2)} = {PLACEHOLDER}")
        else:
            out.append(line)
    if block is not None:
        raise SourceError("BEGIN SOLUTION without END SOLUTION")
    return "\n".join(out)


def student_version(assignment: Assignment) -> nbformat.NotebookNode:
    """The notebook students get: no solutions, no hidden checks, no outputs, no metadata."""
    nb = nbformat.v4.new_notebook(metadata={
        "kernelspec": {"display_name": "Python 3", "language": "python", "name": "python3"},
        "language_info": {"name": "python"}})
    for cell in assignment.notebook.cells:
        if is_hidden(cell):
            continue
        meta = {k: v for k, v in cell.metadata.items() if k in ("editable", "deletable")}
        if cell.cell_type == "code":
            source = strip_solutions(cell.source, assignment.names)
            nb.cells.append(nbformat.v4.new_code_cell(source, metadata=meta))
        elif cell.cell_type == "markdown":
            extra = {"attachments": cell.attachments} if cell.get("attachments") else {}
            nb.cells.append(nbformat.v4.new_markdown_cell(cell.source, metadata=meta, **extra))
        else:
            nb.cells.append(nbformat.v4.new_raw_cell(cell.source, metadata=meta))
    if any(_MARKERS.search(c.source) for c in nb.cells):
        raise SourceError("a solution marker is left in the student version; markers must "
                          "stand on lines of their own")
    nbformat.validate(nb)
    return nb


def solution_version(assignment: Assignment) -> nbformat.NotebookNode:
    """The source as a student with every answer right would submit it (hidden checks removed)."""
    nb = nbformat.from_dict(assignment.notebook)
    nb.cells = [c for c in nb.cells if not is_hidden(c)]
    return nb
