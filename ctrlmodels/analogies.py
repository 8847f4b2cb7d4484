"""Analogous systems: mapping a model of one domain onto its analog in another.

Each :class:`Correspondence` says, for one pair of model classes under one
analogy, which parameter becomes which (possibly as its reciprocal) and
which signal becomes which.  :func:`analog` applies it in either direction;
the mapped model has the same transfer function between corresponding
signals.  The chapter's tables are generated from these correspondences.

Analogies: "force-voltage" (impedance analogy: force ↔ voltage, velocity ↔
current, mass ↔ inductance), "force-current" (mobility analogy: force ↔
current, velocity ↔ voltage, mass ↔ capacitance), and for tanks and heated
bodies "potential-voltage" (head or temperature ↔ voltage, flow ↔ current).
"""

from __future__ import annotations

import dataclasses
import functools
import math

from .electrical import ParallelRC, ParallelRLC, SeriesRLC
from .fluid import LiquidTank
from .lumped import LumpedModel
from .mechanical import MassSpringDamper, RotationalSystem
from .thermal import ThermalMass

ANALOGIES = ("force-voltage", "force-current", "potential-voltage")


@dataclasses.dataclass(frozen=True)
class Correspondence:
    """How ``source`` maps onto ``target`` under ``analogy``.

    ``parameters``: source name -> (target name, reciprocal?);
    ``signals``: source signal -> target signal.
    """

    analogy: str
    source: type
    target: type
    parameters: dict[str, tuple[str, bool]]
    signals: dict[str, str]


CORRESPONDENCES = (
    Correspondence("force-voltage", MassSpringDamper, SeriesRLC,
                   {"m": ("L", False), "b": ("R", False), "k": ("C", True)},
                   {"f": "v_in", "v": "i", "x": "q", "f_b": "v_R", "f_k": "v_C"}),
    Correspondence("force-current", MassSpringDamper, ParallelRLC,
                   {"m": ("C", False), "b": ("R", True), "k": ("L", True)},
                   {"f": "i_s", "v": "v", "x": "lambda", "f_b": "i_R", "f_k": "i_L"}),
    Correspondence("force-voltage", RotationalSystem, SeriesRLC,
                   {"J": ("L", False), "B": ("R", False), "K": ("C", True)},
                   {"tau": "v_in", "omega": "i", "theta": "q", "tau_B": "v_R", "tau_K": "v_C"}),
    Correspondence("force-current", RotationalSystem, ParallelRLC,
                   {"J": ("C", False), "B": ("R", True), "K": ("L", True)},
                   {"tau": "i_s", "omega": "v", "theta": "lambda", "tau_B": "i_R",
                    "tau_K": "i_L"}),
    Correspondence("potential-voltage", LiquidTank, ParallelRC,
                   {"A": ("C", False), "R": ("R", False)},
                   {"q_in": "i_s", "h": "v", "q_out": "i_R"}),
    Correspondence("potential-voltage", ThermalMass, ParallelRC,
                   {"C_th": ("C", False), "R_th": ("R", False)},
                   {"q_in": "i_s", "theta": "v", "q_loss": "i_R"}),
)


def correspondence(source: type, target: type, analogy: str) -> tuple[Correspondence, bool]:
    """The correspondence between two model classes, and whether it runs backwards."""
    if analogy not in ANALOGIES:
        raise ValueError(f"analogy must be one of {', '.join(ANALOGIES)}, got {analogy!r}")
    for c in CORRESPONDENCES:
        if c.analogy == analogy and (c.source, c.target) == (source, target):
            return c, False
        if c.analogy == analogy and (c.source, c.target) == (target, source):
            return c, True
    pairs = ", ".join(f"{c.source.__name__} ↔ {c.target.__name__} ({c.analogy})"
                      for c in CORRESPONDENCES)
    raise ValueError(f"no {analogy} analogy between {source.__name__} and {target.__name__}; "
                     f"known pairs: {pairs}")


def analog(model: LumpedModel, target: type, analogy: str = "force-voltage",
           **fixed: float) -> LumpedModel:
    """The analog of ``model`` in the class ``target`` under ``analogy``.

    ``fixed`` gives target parameters the mapping does not determine, such as
    the ambient temperature of a ThermalMass made from a circuit (whose ground
    stands for the ambient).

    Examples
    --------
    >>> from ctrlmodels import MassSpringDamper, SeriesRLC
    >>> analog(MassSpringDamper(m=2.0, b=4.0, k=50.0), SeriesRLC)
    SeriesRLC(R=4.0, L=2.0, C=0.02)
    """
    c, backwards = correspondence(type(model), target, analogy)
    pairs = c.parameters.items()
    if backwards:
        pairs = [(t, (s, reciprocal)) for s, (t, reciprocal) in pairs]
    values = {new: (_reciprocal(getattr(model, old)) if reciprocal else getattr(model, old))
              for old, (new, reciprocal) in pairs}
    return target(**values, **fixed)


def _reciprocal(x: float) -> float:
    """1/x with 1/0 = inf and 1/inf = 0: a missing damper is a missing (open) resistor."""
    return math.inf if x == 0 else 1 / x


def analog_signal(model_class: type, target: type, signal: str,
                  analogy: str = "force-voltage") -> str:
    """The signal of ``target`` that corresponds to ``signal`` of ``model_class``."""
    c, backwards = correspondence(model_class, target, analogy)
    mapping = {v: k for k, v in c.signals.items()} if backwards else c.signals
    if signal not in mapping:
        raise ValueError(f"signal must be one of {', '.join(mapping)}, got {signal!r}")
    return mapping[signal]


_UNIT_SYMBOLS = {"ohm": "Ω", "henry": "H", "farad": "F"}


def _unit_of(cls: type, name: str, reciprocal: bool = False) -> str:
    """A parameter's declared unit, written for reading: ``N*m*s/rad`` -> ``N·m·s/rad``."""
    unit = cls.parameters()[name]["unit"]
    unit = _UNIT_SYMBOLS.get(unit, unit).replace("**2", "²").replace("*", "·")
    if not reciprocal:
        return unit
    return f"1/({unit})" if any(c in unit for c in "/·") else f"1/{unit}"


@functools.cache
def mapping_rows(source: type, target: type, analogy: str) -> tuple[tuple[str, str], ...]:
    """(source quantity, target quantity) rows: signals first, then parameters."""
    c, backwards = correspondence(source, target, analogy)
    rows = []
    signals = c.signals if not backwards else {v: k for k, v in c.signals.items()}
    for s, t in signals.items():
        rows.append((f"{source.laws().signal(s).description} ${_tex(s)}$",
                     f"{target.laws().signal(t).description} ${_tex(t)}$"))
    params = c.parameters.items() if not backwards else \
        [(t, (s, r)) for s, (t, r) in c.parameters.items()]
    for s, (t, reciprocal) in params:
        rows.append((f"${_tex(s)}$ [{_unit_of(source, s)}]",
                     f"${'1/' if reciprocal else ''}{_tex(t)}$ "
                     f"[{_unit_of(target, t, reciprocal)}]"))
    return tuple(rows)


def mapping_table(source: type, target: type, analogy: str) -> str:
    """The correspondence as a markdown table."""
    rows = mapping_rows(source, target, analogy)
    lines = [f"| {source.__name__} | {target.__name__} ({analogy}) |", "|---|---|"]
    lines += [f"| {a} | {b} |" for a, b in rows]
    return "\n".join(lines)


#: The role of each parameter: energy stored in the flow variable ("storage 1",
#: kinetic/magnetic), in the effort variable ("storage 2", potential/electric),
#: or dissipated.  Reciprocals are stored as they appear in the chapter's table.
ROLES = {
    SeriesRLC: {"L": "storage 1", "C": "storage 2", "R": "dissipation"},
    MassSpringDamper: {"m": "storage 1", "k": "storage 2", "b": "dissipation"},
    RotationalSystem: {"J": "storage 1", "K": "storage 2", "B": "dissipation"},
    LiquidTank: {"A": "storage 2", "R": "dissipation"},
    ThermalMass: {"C_th": "storage 2", "R_th": "dissipation"},
}


def energy_table() -> str:
    """The chapter's energy-storage/dissipation table, from the force-voltage and
    potential-voltage correspondences onto the electrical elements."""
    electrical = ROLES[SeriesRLC]
    lines = ["| System | Energy storage 1 | Energy storage 2 | Energy dissipation |",
             "|---|---|---|---|",
             "| Electrical | " + " | ".join(f"${k}$" for k in electrical) + " |"]
    for cls, analogy, target in ((MassSpringDamper, "force-voltage", SeriesRLC),
                                 (RotationalSystem, "force-voltage", SeriesRLC),
                                 (LiquidTank, "potential-voltage", ParallelRC),
                                 (ThermalMass, "potential-voltage", ParallelRC)):
        c, _ = correspondence(cls, target, analogy)
        cells = {}
        for name, (element, reciprocal) in c.parameters.items():
            role = ROLES[cls][name]
            cells[role] = f"${'1/' if reciprocal else ''}{_tex(name)}$ ↔ ${element}$"
        lines.append(f"| {cls.title} | " + " | ".join(
            cells.get(role, "—") for role in ("storage 1", "storage 2", "dissipation")) + " |")
    return "\n".join(lines)


def _tex(name: str) -> str:
    head, _, tail = name.partition("_")
    head = {"omega": r"\omega", "theta": r"\theta", "tau": r"\tau", "lambda": r"\lambda"}.get(
        head, head)
    return f"{head}_{{{tail}}}" if tail else head


# ---------------------------------------------------------------- the laws side by side

def _law_tex(expr) -> str:
    """An equation of signals as LaTeX, with the ``(t)`` of each signal dropped."""
    import sympy

    return sympy.latex(expr).replace(r"{\left(t \right)}", "")


def laws_table(models) -> str:
    """Each model's conservation law and element laws, one row per model, as markdown.

    Parameters
    ----------
    models : iterable of LumpedModel subclasses
        The model classes to list, in order.

    Returns
    -------
    str
        A markdown table with columns model, conservation law, element laws.
    """
    rows = ["| model | conservation law | element laws |", "|---|---|---|"]
    for cls in models:
        laws = cls.laws()
        conservation = ", ".join(f"${_law_tex(eq)}$" for eq in laws.conservation_laws)
        elements = ", ".join(f"${_law_tex(eq)}$" for eq in laws.element_laws)
        rows.append(f"| {cls.title} | {laws.conservation_name}: {conservation} | {elements} |")
    return "\n".join(rows)


def translate_law(equation, source: type, target: type, analogy: str):
    """A law of ``source`` rewritten in the signal and parameter names of ``target``.

    Every signal ``a(t)`` becomes its counterpart ``b(t)`` and every parameter
    its counterpart (or the reciprocal of it), as the correspondence says.

    Examples
    --------
    >>> from ctrlmodels import MassSpringDamper, SeriesRLC
    >>> spring = MassSpringDamper.laws().element_laws[0]
    >>> translate_law(spring, MassSpringDamper, SeriesRLC, "force-voltage")
    Eq(v_C(t), q(t)/C)
    """
    from .derivation import parameter_symbols, time_signal

    c, backwards = correspondence(source, target, analogy)
    signals = c.signals if not backwards else {v: k for k, v in c.signals.items()}
    params = c.parameters.items() if not backwards else \
        [(t, (s, r)) for s, (t, r) in c.parameters.items()]
    p_source, p_target = parameter_symbols(source), parameter_symbols(target)
    names = {time_signal(a): time_signal(b) for a, b in signals.items()}
    names |= {p_source[a]: 1 / p_target[b] if reciprocal else p_target[b]
              for a, (b, reciprocal) in params}
    return equation.subs(names, simultaneous=True)


def follows_from(translated, target: type) -> bool:
    """Whether a translated conservation law is ``target``'s own, up to sign.

    ``target``'s conservation law has each element law put in for the signals
    that ``translated`` does not name; the two must then agree.
    """
    import sympy

    laws = target.laws()
    used = {f.func.__name__ for f in translated.atoms(sympy.core.function.AppliedUndef)}
    own = laws.conservation_laws[0]
    for law in laws.element_laws:
        if law.lhs.func.__name__ not in used:
            own = own.subs(law.lhs, law.rhs)
    e1, e2 = translated.lhs - translated.rhs, own.lhs - own.rhs
    return sympy.simplify(e1 + e2) == 0 or sympy.simplify(e1 - e2) == 0


def law_table(source: type, target: type, analogy: str) -> str:
    """Every law of ``source`` beside its translation, then ``target``'s own laws.

    Returns
    -------
    str
        Markdown: a table with one row per conservation and element law of
        ``source`` (kind, the law, the law renamed under ``analogy``), and a
        line with ``target``'s own element and conservation laws to compare.
    """
    laws = source.laws()
    rows = [f"| law | {source.__name__} | renamed ({analogy}) |", "|---|---|---|"]
    for kind, group in (("conservation", laws.conservation_laws),
                        ("element", laws.element_laws)):
        for eq in group:
            renamed = translate_law(eq, source, target, analogy)
            rows.append(f"| {kind} | ${_law_tex(eq)}$ | ${_law_tex(renamed)}$ |")
    own = "; ".join(f"${_law_tex(eq)}$" for eq in (*target.laws().element_laws,
                                                    *target.laws().conservation_laws))
    return "\n".join(rows) + f"\n\n{target.__name__}'s own laws: {own}"


def tf_comparison_table(model: LumpedModel, other: LumpedModel, analogy: str) -> str:
    """For each output of ``model``, its transfer function beside its analog's in ``other``.

    Returns
    -------
    str
        A markdown table: the two transfer functions' names, the numerator
        and denominator coefficients of ``model``'s, and whether ``other``'s
        has the same coefficients (to 1e-12 relative).
    """
    import numpy as np

    source, target = type(model), type(other)
    u = model.default_input
    u_analog = analog_signal(source, target, u, analogy)
    rows = [f"| {source.__name__} | {target.__name__} | numerator | denominator | identical |",
            "|---|---|---|---|---|"]
    for y in model.outputs():
        y_analog = analog_signal(source, target, y, analogy)
        (n1, d1), (n2, d2) = model.coefficients(y), other.coefficients(y_analog)
        same = (len(n1) == len(n2) and len(d1) == len(d2)
                and bool(np.allclose(n1, n2, rtol=1e-12)) and bool(np.allclose(d1, d2, rtol=1e-12)))
        rows.append(f"| ${_tex(y)}/{_tex(u)}$ | ${_tex(y_analog)}/{_tex(u_analog)}$ "
                    f"| {', '.join(f'{c:.4g}' for c in n1)} "
                    f"| {', '.join(f'{c:.4g}' for c in d1)} | {same} |")
    return "\n".join(rows)
