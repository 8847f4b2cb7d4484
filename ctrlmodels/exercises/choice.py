"""Conceptual multiple-choice answers, with an explanation for each wrong option."""

from __future__ import annotations

import dataclasses
import numbers
import re
import string
import types
from collections.abc import Mapping, Sequence

from .feedback import Feedback

LETTERS = string.ascii_uppercase


def _normal(text: str) -> str:
    """Case, spacing, a leading article and trailing punctuation do not matter."""
    text = re.sub(r"\s+", " ", text.strip().casefold()).strip(" .!")
    return re.sub(r"^(a|an|the) ", "", text)


@dataclasses.dataclass(frozen=True, init=False)
class Choice:
    """One right option among several.

    An answer may be the option's text (case, spacing, a leading article and
    a final full stop do not matter), its letter (``"B"``, ``"b)"``,
    ``"(b)"``) or its 0-based index as in Python (``1`` for B).  A wrong
    answer is told the explanation given for the option chosen.

    Parameters
    ----------
    correct : str
        The right option, one of ``options`` [-].
    options : list of str
        All options, in the order shown (lettered A, B, C, ...) [-], at least 2.
    explanations : dict of str to str, optional
        Why an option is right or wrong, by option text [-].

    Examples
    --------
    >>> q = Choice("capacitor", ["resistor", "inductor", "capacitor"],
    ...            {"inductor": "The inductor is the analog of the mass."})
    >>> bool(q.check("C")), bool(q.check("a capacitor")), q.check(1).message
    (True, True, 'Not B (inductor): The inductor is the analog of the mass.')
    """

    correct: str
    options: tuple[str, ...]
    explanations: Mapping[str, str]

    def __init__(self, correct: str, options: Sequence[str],
                 explanations: Mapping[str, str] | None = None):
        if isinstance(options, str) or not all(isinstance(o, str) for o in options):
            raise TypeError(f"options must be a list of str, got {options!r}")
        options = tuple(options)
        if not 2 <= len(options) <= len(LETTERS):
            raise ValueError(f"options must hold 2 to {len(LETTERS)} options, got {len(options)}")
        if len({_normal(o) for o in options}) != len(options):
            raise ValueError(f"options must differ (ignoring case and articles): {options!r}")
        if correct not in options:
            raise ValueError(f"correct must be one of the options, got {correct!r}")
        explanations = dict(explanations or {})
        stray = set(explanations) - set(options)
        if stray:
            raise ValueError(f"explanations for options that do not exist: {sorted(stray)}")
        object.__setattr__(self, "correct", correct)
        object.__setattr__(self, "options", options)
        object.__setattr__(self, "explanations", types.MappingProxyType(explanations))

    @property
    def key(self) -> str:
        """The right option's text."""
        return self.correct

    @property
    def key_text(self) -> str:
        """The right option with its letter, for an answer key, e.g. ``'C (capacitor)'``."""
        return f"{LETTERS[self.options.index(self.correct)]} ({self.correct})"

    @property
    def answer_format(self) -> str:
        """How to give the answer, in markdown."""
        return "the letter of an option (`\"B\"`) or its text"

    def lettered(self) -> list[str]:
        """The options as shown: ``'A. resistor'``, ``'B. inductor'``, ..."""
        return [f"{LETTERS[i]}. {o}" for i, o in enumerate(self.options)]

    def _chosen(self, answer) -> str | None:
        if isinstance(answer, bool):
            return None
        if isinstance(answer, numbers.Integral):
            index = int(answer)
            return self.options[index] if 0 <= index < len(self.options) else None
        if not isinstance(answer, str):
            return None
        text = answer.strip()
        letter = re.fullmatch(r"\(?([A-Za-z])[).:]?", text)
        if letter:
            index = LETTERS.find(letter.group(1).upper())
            return self.options[index] if index < len(self.options) else None
        wanted = _normal(text)
        return next((o for o in self.options if _normal(o) == wanted), None)

    def check(self, answer) -> Feedback:
        """Check ``answer``; never raises.

        Returns
        -------
        Feedback
            Worth 1 point [points].
        """
        try:
            chosen = self._chosen(answer)
        except Exception:
            chosen = None
        if chosen is None:
            if answer is None or answer is Ellipsis:
                return Feedback.wrong("No answer given yet: replace None (or ...) by the letter "
                                      "of your choice, e.g. \"B\".")
            options = "; ".join(self.lettered())
            shown = answer if isinstance(answer, (str, int)) else type(answer).__name__
            return Feedback.wrong(f"{str(shown)[:60]!r} is not one of the options ({options}): "
                                  "give a letter or an option's text.")
        letter = LETTERS[self.options.index(chosen)]
        explanation = self.explanations.get(chosen, "")
        if chosen == self.correct:
            return Feedback.right(f"Correct: {letter} ({chosen}). {explanation}".strip())
        return Feedback.wrong(f"Not {letter} ({chosen}): " +
                              (explanation or "that is not the answer. Try another option."))

    def to_quiz(self) -> dict:
        """One jupyterquiz "many_choice" question (its ``question`` text left empty)."""
        answers = []
        for option in self.options:
            right = option == self.correct
            feedback = self.explanations.get(option, "") or ("Correct." if right else
                                                              "Not this one.")
            answers.append({"answer": option, "correct": right,
                            "feedback": ("Correct. " if right and not feedback.startswith(
                                "Correct") else "") + feedback})
        return {"question": "", "type": "many_choice", "answers": answers}
