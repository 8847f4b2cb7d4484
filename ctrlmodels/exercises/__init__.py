"""Self-check exercises for the chapter notebooks, with feedback that helps.

A student gets the set of a notebook and checks answers where they are written::

    from ctrlmodels.exercises import exercise_set
    exercises = exercise_set("12-self-check")
    exercises["tau"]                 # shows the question and how to answer
    exercises["tau"].check("1 ms")   # ✅ or ❌ with a diagnosis
    exercises.quiz()                 # the same questions as a quiz that needs no kernel

Answers are checked by :class:`Numeric` (a number with its unit, a
tolerance, and diagnoses of powers of ten, unit slips, signs and named wrong
formulas), :class:`Symbolic` (equivalence with sympy), :class:`ElementLaws` (laws the student
writes, their transfer function derived and compared) or :class:`Choice`.  A hint
shows on request and after a wrong answer; a worked solution, where an exercise has
one, with ``exercises["key"].solution()`` once an answer has been checked.
Every key is computed by the ctrlmodels models.  Importing this package
builds nothing: a set is made on its first :func:`exercise_set` call, and
pint and jupyterquiz are loaded only when needed.
"""

from .catalog import SET_KEYS, all_sets, exercise_set
from .choice import Choice
from .exercise import Exercise, ExerciseSet
from .feedback import Feedback
from .numeric import Numeric
from .symbolic import ElementLaws, Symbolic

__all__ = ["Feedback", "Numeric", "Symbolic", "ElementLaws", "Choice", "Exercise", "ExerciseSet",
           "exercise_set", "all_sets", "SET_KEYS"]
