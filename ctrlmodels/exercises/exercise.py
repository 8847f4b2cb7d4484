"""An exercise (prompt, check, points, hint, worked solution) and a set of them for one notebook."""

from __future__ import annotations

import collections
import copy
import html
import random
import re
from collections.abc import Iterable, Iterator

from .choice import Choice
from .feedback import Feedback
from .numeric import Numeric
from .symbolic import Symbolic

_KEY = re.compile(r"[A-Za-z][A-Za-z0-9_-]*")
_QUIZZES_SHOWN = collections.Counter()      # per set key, so every quiz on a page has its own id

# jupyterquiz typesets a quiz 500 ms after its script runs.  On a static page whose
# MathJax loads deferred, MathJax may not be ready by then: the script then fails on
# ``version[0]``, or loads a second MathJax from a CDN over the page's own.  This
# replacement waits for the page's MathJax, whenever it is ready.
_JQ_TYPESET = re.compile(r"    // Trigger MathJax typesetting if available.*?"
                         r"(?=    // if \(typeof MathJax)", re.S)
_TYPESET_WHEN_READY = """    // Typeset the quiz when the page's MathJax is ready (ctrlmodels).
    const typesetQuiz = () => {
        const mathjax = globalThis.MathJax;
        if (mathjax && mathjax.startup && mathjax.startup.promise) {
            mathjax.startup.promise.then(() => mathjax.typesetPromise([container]));
        } else if (mathjax && mathjax.Hub) {
            mathjax.Hub.Queue(["Typeset", mathjax.Hub, container]);
        }
    };
    if (document.readyState === "complete" || typeof addEventListener !== "function") {
        typesetQuiz();
    } else {
        addEventListener("load", typesetQuiz);
    }
"""


#: Opens a question's worked solution once the question has feedback, that is once it has
#: been answered (a click on a choice, Enter in a number field: the key press is caught on
#: its way to jupyterquiz's handler); installed once per page.
REVEAL_SOLUTIONS = """
// Worked solutions open after the first answer to their question (ctrlmodels).
if (!globalThis.ctrlmodelsRevealSolutions) {
    globalThis.ctrlmodelsRevealSolutions = true;
    const reveal = (event) => {
        const question = event.target && event.target.closest && event.target.closest(".Quiz");
        if (!question) return;
        setTimeout(() => {                          // after jupyterquiz's own handler
            const feedback = question.querySelector(".Feedback");
            if (!feedback || !feedback.textContent.trim()) return;
            question.querySelectorAll(".ctrlmodels-solution[hidden]")
                .forEach((solution) => { solution.hidden = false; });
            question.querySelectorAll(".ctrlmodels-locked")
                .forEach((note) => { note.hidden = true; });
        }, 0);
    };
    // capture: jupyterquiz's own handlers blur the field (a later keyup has no question)
    document.addEventListener("click", reveal, true);
    document.addEventListener("keypress", reveal, true);
}
"""


def quiz_script(script: str) -> str:
    """jupyterquiz's quiz script with its MathJax timer replaced (see ``_JQ_TYPESET``) and
    :data:`REVEAL_SOLUTIONS` added."""
    return _JQ_TYPESET.sub(lambda _: _TYPESET_WHEN_READY, script, count=1) + REVEAL_SOLUTIONS
CHECKS = (Numeric, Symbolic, Choice)


def _is_blank(answer) -> bool:
    """No answer yet: the notebook's placeholder ``...`` or None."""
    return answer is None or answer is Ellipsis


class Solution:
    """A worked solution (or the request to try first), markdown; renders in a notebook."""

    __slots__ = ("text",)

    def __init__(self, text: str):
        self.text = text

    def _repr_markdown_(self) -> str:
        return self.text

    def __str__(self) -> str:
        return self.text

    def __repr__(self) -> str:
        return f"Solution({self.text[:60]!r}...)"


def markdown_to_html(text: str) -> str:
    """The little markdown a prompt or a worked solution uses (paragraphs, ``**bold**``,
    ``*em*``, `` `code` ``, fenced code blocks, ``$math$`` and ``$$math$$``) as HTML for a
    jupyterquiz question.

    Math becomes plain Unicode text (:func:`latex_to_text`): a quiz is HTML set by
    script, which neither JupyterLab nor every static page typesets.
    """
    blocks = re.split(r"```\w*\n(.*?)\n```", text, flags=re.S)
    html_blocks = [f"<pre><code>{html.escape(block, quote=False)}</code></pre>" if i % 2
                   else _inline_markdown_to_html(block) for i, block in enumerate(blocks)]
    return "<br><br>".join(b for b in html_blocks if b)


def _inline_markdown_to_html(text: str) -> str:
    parts = re.split(r"(\$\$.+?\$\$|\$.+?\$)", text, flags=re.S)
    out = []
    for i, part in enumerate(parts):
        if i % 2:                       # math as plain text: typeset nowhere, read everywhere
            out.append(html.escape(latex_to_text(part.strip("$")), quote=False))
            continue
        part = html.escape(part, quote=False)
        part = re.sub(r"`([^`]+)`", r"<code>\1</code>", part)
        part = re.sub(r"\*\*(.+?)\*\*", r"<b>\1</b>", part)
        part = re.sub(r"(?<![\w*])\*(?!\s)(.+?)(?<!\s)\*(?![\w*])", r"<i>\1</i>", part)
        out.append(part)
    paragraphs = re.split(r"\n\s*\n", "".join(out).strip())
    return "<br><br>".join(p.replace("\n", " ") for p in paragraphs if p)


_SYMBOLS = {r"\omega": "ω", r"\Omega": "Ω", r"\zeta": "ζ", r"\tau": "τ", r"\theta": "θ",
            r"\Theta": "Θ", r"\mu": "µ", r"\pi": "π", r"\lambda": "λ", r"\Lambda": "Λ",
            r"\sigma": "σ", r"\alpha": "α", r"\cdot": "·", r"\times": "×", r"\approx": "≈",
            r"\leftrightarrow": "↔", r"\to": "→", r"\infty": "∞", r"\pm": "±", r"\,": " ",
            r"\;": " ", r"\ ": " ", r"\degree": "°", r"\circ": "°", r"\%": "%",
            r"\parallel": "∥", r"\mp": "∓", r"\varphi": "φ", r"\Phi": "Φ", r"\left": "",
            r"\right": "", r"\lim": "lim", r"\quad": " "}
_SUBSCRIPTS = str.maketrans("0123456789aehijklmnoprstuvx", "₀₁₂₃₄₅₆₇₈₉ₐₑₕᵢⱼₖₗₘₙₒₚᵣₛₜᵤᵥₓ")
_SUPERSCRIPTS = str.maketrans("0123456789-+n", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻⁺ⁿ")


def latex_to_text(math: str) -> str:
    """Simple inline LaTeX as Unicode text.

    ``\\omega_n^2`` -> ``ωₙ²``, ``\\frac{a}{b}`` -> ``a/b``, ``\\sqrt{x}`` -> ``√(x)``.
    """
    text = re.sub(r"\\ddot\s*(\\?[A-Za-z]+)", r"d²\1/dt²", math)    # time derivatives
    text = re.sub(r"\\dot\s*(\\?[A-Za-z]+)", r"d\1/dt", text)
    for command, symbol in sorted(_SYMBOLS.items(), key=lambda kv: -len(kv[0])):
        text = text.replace(command, symbol)

    def sub(match):
        body = match.group(1) or match.group(2)
        table = _SUBSCRIPTS if match.group(0)[0] == "_" else _SUPERSCRIPTS
        converted = body.translate(table)
        same = converted == body
        return (("_" if match.group(0)[0] == "_" else "^") + body) if same else converted
    for _ in range(3):                  # innermost first: scripts, then fractions and roots
        text = re.sub(r"[_^](?:\{([^{}]*)\}|(\w))", sub, text)
        text = re.sub(r"\\frac\{([^{}]*)\}\{([^{}]*)\}", r"(\1)/(\2)", text)
        text = re.sub(r"\\sqrt\{([^{}]*)\}", r"√(\1)", text)
        text = re.sub(r"\\(?:mathrm|text|operatorname)\{([^{}]*)\}", r"\1", text)
    simple = r"([^()\s+\-·/]+(?:\([^()\s]*\))?)"     # a name or number, maybe with "(s)"
    text = re.sub(rf"\({simple}\)(?=/)", r"\1", text)       # (R₂)/(...) -> R₂/(...)
    text = re.sub(rf"(?<=/)\({simple}\)", r"\1", text)
    return text.replace("{", "").replace("}", "").replace("\\", "")


class Exercise:
    """One self-check question: a prompt, the check of its answer, points and a hint.

    Parameters
    ----------
    key : str
        Name of the exercise within its set, e.g. ``"tau"`` [-].
    prompt : str
        The question, markdown with ``$...$`` math [-].
    check : Numeric, Symbolic or Choice
        How an answer is checked; ``exercise.checker`` afterwards [-].
    points : float
        Points the exercise is worth [points], > 0.
    hint : str
        A hint shown on request (under *Hint* in the exercise's display, and by
        ``solution()`` before an attempt) and with the feedback on a wrong answer, never
        with the reply to no answer yet; markdown [-].
    solution : str
        A worked solution, markdown [-]; ``exercise.solution()`` shows it once an
        answer has been checked (before that it asks for an attempt first).

    Notes
    -----
    ``exercise.check(answer)`` is what a student calls.  ``exercise.key`` names
    the exercise; the expected answer is ``exercise.answer_key``
    (``exercise.checker.key``).

    Examples
    --------
    >>> ex = Exercise("tau", "The time constant of ...?", Numeric(1.0, "ms"))
    >>> ex.check("1 ms").points, ex.check("1 s").points
    (1.0, 0.0)
    """

    __slots__ = ("key", "prompt", "checker", "points", "hint", "_quiz", "worked_solution",
                 "_attempted")

    def __init__(self, key: str, prompt: str, check: Numeric | Symbolic | Choice,
                 points: float = 1, hint: str = "", solution: str = ""):
        if not isinstance(key, str) or not _KEY.fullmatch(key):
            raise ValueError(f"key must be a name such as 'tau' (letters, digits, _ and -), "
                             f"got {key!r}")
        if not isinstance(prompt, str) or not prompt.strip():
            raise ValueError(f"prompt must be a non-empty str, got {prompt!r}")
        if not isinstance(check, CHECKS):
            raise TypeError(f"check must be a Numeric, Symbolic or Choice, got {check!r}")
        if isinstance(points, bool) or not isinstance(points, (int, float)) or not points > 0:
            raise ValueError(f"points must be > 0 [points], got {points!r}")
        if not isinstance(hint, str):
            raise TypeError(f"hint must be a str, got {hint!r}")
        if not isinstance(solution, str):
            raise TypeError(f"solution must be a str, got {solution!r}")
        for name, value in (("key", key), ("prompt", prompt.strip()), ("checker", check),
                            ("points", float(points)), ("hint", hint.strip()), ("_quiz", None),
                            ("worked_solution", solution.strip()), ("_attempted", False)):
            object.__setattr__(self, name, value)

    def __setattr__(self, name, value):
        raise AttributeError(f"an Exercise cannot be changed (tried to set {name})")

    def __repr__(self) -> str:
        return (f"Exercise(key={self.key!r}, check={type(self.checker).__name__}, "
                f"points={self.points:g})")

    def __eq__(self, other) -> bool:
        if not isinstance(other, Exercise):
            return NotImplemented
        return all(getattr(self, n) == getattr(other, n)
                   for n in (*self.__slots__[:5], "worked_solution"))

    __hash__ = None

    @property
    def answer_key(self):
        """The expected answer: a float in the check's unit, a sympy expression or an option."""
        return self.checker.key

    @property
    def max_points(self) -> float:
        """Points the exercise is worth [points]."""
        return self.points

    def check(self, answer) -> Feedback:
        """Check a student's ``answer``; never raises.

        Returns
        -------
        Feedback
            Points out of ``self.points`` [points]; a wrong answer carries the hint, the
            reply to no answer yet (None, ``...``) does not.
        """
        blank = getattr(self.checker, "is_blank", _is_blank)
        attempted = False
        try:
            attempted = not blank(answer)
            if attempted:
                object.__setattr__(self, "_attempted", True)
            feedback = self.checker.check(answer)
        except Exception as exc:       # a check must never take a notebook down
            feedback = Feedback.wrong(f"Could not check this answer ({type(exc).__name__}).")
        feedback = feedback.scaled(self.points)
        if attempted and not feedback.correct and self.hint:
            feedback = Feedback(False, f"{feedback.message} *Hint:* {self.hint}",
                                feedback.points, feedback.max_points)
        return feedback

    def solution(self) -> Solution:
        """The worked solution, once an answer to this exercise has been checked.

        Before any attempt (an answer other than None or ``...`` given to
        :meth:`check`) it says to try first, and where the hint is: a notebook stores
        this cell's output, and the hint is the student's to open, not shown for them.
        """
        if not self.worked_solution:
            return Solution(f"**{self.key}** has no worked solution; its hint: {self.hint}")
        if not self._attempted:
            hint = " The hint is under the exercise, folded." if self.hint else ""
            return Solution(f"Try **{self.key}** first: the worked solution opens once you "
                            f"have checked an answer with `.check(...)`.{hint}")
        return Solution(f"**Worked solution of {self.key}.**\n\n{self.worked_solution}")

    def _repr_markdown_(self) -> str:
        points = f"{self.points:g} point" + ("" if self.points == 1 else "s")
        parts = [f"**{self.key}** ({points}). {self.prompt}"]
        if isinstance(self.checker, Choice):
            parts.append("\n".join(f"- {line}" for line in self.checker.lettered()))
        parts.append(f"*To answer*, call `.check(...)` on this exercise with "
                     f"{self.checker.answer_format}.")
        if self.hint:
            parts.append(f"<details><summary>Hint</summary>\n\n{self.hint}\n\n</details>")
        if self.worked_solution:
            parts.append("*Worked solution:* call `.solution()` on this exercise once you have "
                         "checked an answer.")
        return "\n\n".join(parts)

    def _quiz_help(self) -> str:
        """The hint, open on request, and the worked solution, hidden until the question has
        been answered once (:data:`REVEAL_SOLUTIONS` opens it), as HTML."""
        parts = []
        if self.hint:
            parts.append(f'<details class="ctrlmodels-hint"><summary>Hint</summary>'
                         f'{markdown_to_html(self.hint)}</details>')
        if self.worked_solution:
            parts.append('<p class="ctrlmodels-locked"><i>The worked solution opens once you '
                         'have answered.</i></p><details class="ctrlmodels-solution" hidden>'
                         f'<summary>Worked solution</summary>'
                         f'{markdown_to_html(self.worked_solution)}</details>')
        return "".join(parts)

    def to_quiz(self) -> dict:
        """The exercise as one jupyterquiz question (a dict of its JSON format).

        Texts are HTML (jupyterquiz sets them as ``innerHTML``), with ``$...$``
        math left for MathJax.  Built once; each call returns a fresh copy.
        """
        if self._quiz is None:
            question = self.checker.to_quiz()
            text = markdown_to_html(self.prompt)
            if isinstance(self.checker, Numeric):
                text += f"<br><br>(Answer in {html.escape(self.checker.unit)}.)" \
                    if self.checker.unit else "<br><br>(A pure number.)"
            elif isinstance(self.checker, Symbolic):
                text += "<br><br>(On this page: pick the expression that is right.)"
            question["question"] = text + self._quiz_help()
            for answer in question["answers"]:
                for field in ("answer", "feedback"):
                    if field in answer:
                        answer[field] = html.escape(answer[field], quote=False)
            object.__setattr__(self, "_quiz", question)
        return copy.deepcopy(self._quiz)


class ExerciseSet:
    """The self-check exercises of one notebook.

    Parameters
    ----------
    key : str
        The notebook's key, e.g. ``"01-first-order-circuits"`` [-].
    title : str
        Title shown above the exercises [-].
    exercises : iterable of Exercise
        The exercises, with distinct keys [-], at least one.

    Examples
    --------
    >>> exercises = ExerciseSet("demo", "Demo", [Exercise("tau", "τ?", Numeric(1.0, "ms"))])
    >>> exercises["tau"].check("1 ms").correct, exercises.max_points, len(exercises)
    (True, 1.0, 1)
    """

    __slots__ = ("key", "title", "_exercises")

    def __init__(self, key: str, title: str, exercises: Iterable[Exercise]):
        exercises = tuple(exercises)
        if not exercises or not all(isinstance(e, Exercise) for e in exercises):
            raise TypeError("exercises must be a non-empty sequence of Exercise")
        keys = [e.key for e in exercises]
        if len(set(keys)) != len(keys):
            raise ValueError(f"exercise keys must differ, got {keys}")
        object.__setattr__(self, "key", str(key))
        object.__setattr__(self, "title", str(title))
        object.__setattr__(self, "_exercises", exercises)

    def __setattr__(self, name, value):
        raise AttributeError(f"an ExerciseSet cannot be changed (tried to set {name})")

    def __repr__(self) -> str:
        return f"ExerciseSet({self.key!r}, {len(self)} exercises: {', '.join(self.keys())})"

    def __len__(self) -> int:
        return len(self._exercises)

    def __iter__(self) -> Iterator[Exercise]:
        return iter(self._exercises)

    def __contains__(self, key) -> bool:
        return key in self.keys()

    def __getitem__(self, key: str | int) -> Exercise:
        """The exercise named ``key``, or the one at position ``key``."""
        if isinstance(key, int) and not isinstance(key, bool):
            return self._exercises[key]
        for exercise in self._exercises:
            if exercise.key == key:
                return exercise
        raise KeyError(f"no exercise {key!r} in {self.key}; it has {', '.join(self.keys())}")

    def keys(self) -> list[str]:
        """The exercise keys, in order."""
        return [e.key for e in self._exercises]

    @property
    def max_points(self) -> float:
        """Points the whole set is worth [points]."""
        return sum(e.points for e in self._exercises)

    def check(self, key: str, answer) -> Feedback:
        """``self[key].check(answer)``."""
        return self[key].check(answer)

    def to_quiz(self) -> list[dict]:
        """All exercises as jupyterquiz questions, in order."""
        return [e.to_quiz() for e in self._exercises]

    def quiz(self, **options) -> None:
        """Show the exercises as an interactive quiz that needs no kernel.

        jupyterquiz's ``display_quiz`` emits the questions, its JavaScript and
        its styles as the cell's output (an HTML and a JavaScript output, the
        questions embedded), so the quiz keeps working where the stored
        notebook is rendered as HTML (the Jupyter Book site).  Keyword
        ``options`` go to ``display_quiz`` (``shuffle_answers`` is True unless
        given).

        jupyterquiz names the quiz's element with random letters; they are
        drawn here from a generator seeded by the set's key and how many of its
        quizzes this process has shown, so a notebook run top to bottom stores
        the same output every time (nbval compares it) while two quizzes on one
        page still differ.  The caller's ``random`` state is left as it was.
        The quiz script waits for the page's MathJax before typesetting
        (:func:`quiz_script`).
        """
        from IPython.display import HTML, Javascript, display
        from IPython.utils.capture import capture_output
        from jupyterquiz import display_quiz

        options.setdefault("shuffle_answers", True)
        questions = self.to_quiz()
        _QUIZZES_SHOWN[self.key] += 1
        state = random.getstate()
        random.seed(f"ctrlmodels.exercises {self.key} {_QUIZZES_SHOWN[self.key]}")
        try:
            with capture_output(stdout=False, stderr=False) as captured:
                display_quiz(questions, **options)
        finally:
            random.setstate(state)
        for output in captured.outputs:
            if "application/javascript" in output.data:
                display(Javascript(quiz_script(output.data["application/javascript"])))
            else:
                display(HTML(output.data["text/html"]))

    def _repr_markdown_(self) -> str:
        lines = [f"### {self.title}",
                 f"{len(self)} exercises, {self.max_points:g} points. Check an answer with "
                 f"`exercise_set(\"{self.key}\")[\"{self[0].key}\"].check(answer)` (the name "
                 "in bold picks the exercise)."]
        lines += [f"{i}. " + e._repr_markdown_().replace("\n", "\n   ")
                  for i, e in enumerate(self._exercises, start=1)]
        return "\n\n".join(lines)
