"""The result of checking one answer."""

from __future__ import annotations

import dataclasses


@dataclasses.dataclass(frozen=True)
class Feedback:
    """What a check says about one answer.

    Parameters
    ----------
    correct : bool
        Whether the answer is accepted [-].
    message : str
        What to tell the student, markdown [-].
    points : float
        Points earned [points], 0 <= points <= max_points.
    max_points : float
        Points the question is worth [points], > 0.

    Notes
    -----
    ``bool(feedback)`` is ``feedback.correct``, so ``assert ex.check(answer)`` reads naturally.
    In a notebook it renders as ✅ or ❌ followed by the message.

    Examples
    --------
    >>> fb = Feedback(True, "Correct.", 1.0, 1.0)
    >>> bool(fb), fb._repr_markdown_()
    (True, '✅ Correct.')
    """

    correct: bool
    message: str
    points: float
    max_points: float

    def __post_init__(self):
        if not self.max_points > 0:
            raise ValueError(f"max_points must be > 0 [points], got {self.max_points!r}")
        if not 0 <= self.points <= self.max_points:
            raise ValueError(f"points must be between 0 and max_points = {self.max_points!r} "
                             f"[points], got {self.points!r}")

    def __bool__(self) -> bool:
        return bool(self.correct)

    @property
    def mark(self) -> str:
        """✅ for a correct answer, ❌ otherwise."""
        return "✅" if self.correct else "❌"

    def _repr_markdown_(self) -> str:
        return f"{self.mark} {self.message}"

    def __str__(self) -> str:
        return self._repr_markdown_()

    @classmethod
    def right(cls, message: str, max_points: float = 1.0) -> Feedback:
        """Full marks with ``message``."""
        return cls(True, message, max_points, max_points)

    @classmethod
    def wrong(cls, message: str, max_points: float = 1.0) -> Feedback:
        """No marks, with ``message``."""
        return cls(False, message, 0.0, max_points)

    def scaled(self, max_points: float) -> Feedback:
        """The same verdict worth ``max_points`` [points] in all."""
        return Feedback(self.correct, self.message, self.points / self.max_points * max_points,
                        max_points)
