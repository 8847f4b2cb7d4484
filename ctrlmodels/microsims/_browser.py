"""What every microsim shares: one anywidget that the browser draws.

A microsim is a widget whose traits are its parameters and switches.  Its view
(an ES module: the physics that :mod:`._codegen` prints from the model's laws,
the library in ``js/`` and the microsim's own script) draws the plot, the drawing,
the readouts and its controls, and redraws on every move without the kernel, so
the same widget runs live on a static web page from its stored state.

The Python side keeps the reference: each microsim's pure response function
gives the readouts (``readouts``) that tests compare with the page, and draws the
static picture for readers without JavaScript (nbconvert, PDF).
"""

from __future__ import annotations

import base64
import functools
import html
import io
import json
from pathlib import Path
from typing import ClassVar

import anywidget
import traitlets

JS = Path(__file__).with_name("js")
LIBRARY = ("format.js", "lti.js", "svgplot.js")    # shared by every view, in this order


class Parameter(traitlets.Float):
    """A microsim parameter in SI units, ``low`` to ``high`` (the slider's range); a
    value outside is refused with an error naming the parameter, range and value."""

    def __init__(self, default: float, low: float, high: float, unit: str, **kwargs):
        super().__init__(default, **kwargs)
        self.low, self.high, self.unit = low, high, unit
        self.tag(sync=True)

    def validate(self, obj, value):
        value = super().validate(obj, value)
        slack = 1e-9 * (self.high - self.low)
        if not self.low - slack <= value <= self.high + slack:
            raise ValueError(f"{self.name} must be between {self.low:g} and {self.high:g} "
                             f"{self.unit} on this microsim, got {value!r}")
        return value


class Choice(traitlets.Unicode):
    """A microsim's switch among named ``options``; another value is refused with an
    error naming the switch, the options and the value."""

    def __init__(self, default: str, options, **kwargs):
        super().__init__(default, **kwargs)
        self.options = tuple(options)
        self.tag(sync=True)

    def validate(self, obj, value):
        if value not in self.options:
            raise ValueError(f"{self.name} must be one of {', '.join(self.options)}, "
                             f"got {value!r}")
        return value


@functools.cache
def module(view_class) -> str:
    """The view's ES module: generated physics, the library, the view's script."""
    parts = [f"// the physics, printed by sympy from the models' laws\n{view_class.physics()}"]
    parts += [f"// ---- {name}\n{(JS / name).read_text()}" for name in
              (*LIBRARY, *view_class.LIBRARY_EXTRA, view_class.SCRIPT)]
    return "\n".join(parts)


class Microsim(anywidget.AnyWidget):
    """Base of the microsims: parameters are :class:`Parameter` traits.

    A subclass names its ``SCRIPT`` in ``js/`` (and in ``LIBRARY_EXTRA`` any other
    files of ``js/`` it uses, loaded after the shared library) and defines ``physics()`` (the
    generated JavaScript its script reads), ``settings()`` (constants for the
    script: tolerances, colours, slider steps, ...), ``readouts`` and
    ``static_figure()`` (a matplotlib figure of the state shown).
    """

    SCRIPT: ClassVar[str]
    LIBRARY_EXTRA: ClassVar[tuple[str, ...]] = ()   # more files of js/ its script needs
    settings_ = traitlets.Dict().tag(sync=True)     # what settings() returns

    def __init__(self, **values):
        unknown = set(values) - set(self.parameters())
        if unknown:
            raise TypeError(f"{type(self).__name__} takes {', '.join(self.parameters())}; "
                            f"got {', '.join(sorted(unknown))}")
        super().__init__(_esm=module(type(self)), settings_=self.settings(), **values)

    @classmethod
    def parameters(cls) -> dict[str, Parameter]:
        """Name -> trait of each parameter, in the order the class defines them."""
        return {name: trait for klass in reversed(cls.__mro__)
                for name, trait in vars(klass).items() if isinstance(trait, Parameter)}

    @classmethod
    def physics(cls) -> str:
        raise NotImplementedError

    def settings(self) -> dict:
        ranges = {name: [t.low, t.high] for name, t in self.parameters().items()}
        defaults = {name: t.default_value for name, t in self.parameters().items()}
        return {"ranges": ranges, "defaults": defaults}

    def values(self) -> dict[str, float]:
        """The parameters' current values (SI units)."""
        return {name: getattr(self, name) for name in self.parameters()}

    def update(self, **values: float) -> None:
        """Set parameters from code (SI units), all checked before any is set."""
        params = self.parameters()
        for name, value in values.items():
            if name not in params:
                raise TypeError(f"update() takes {', '.join(params)}; got {name!r}")
            params[name].validate(self, value)
        with self.hold_trait_notifications(), self.hold_sync():
            for name, value in values.items():
                setattr(self, name, value)

    def reset(self) -> None:
        """Every parameter back to its default."""
        self.update(**{name: t.default_value for name, t in self.parameters().items()})

    def static_figure(self):
        raise NotImplementedError

    def static_html(self) -> str:
        """The microsim as it stands, as HTML that needs no JavaScript: a picture with
        its alt text."""
        buffer = io.BytesIO()
        self.static_figure().savefig(buffer, format="png", metadata={"Software": None})
        image = base64.b64encode(buffer.getvalue()).decode("ascii")
        return (f"<img class=\"microsim-static\" alt=\"{html.escape(self.alt_text())}\" "
                f"data-microsim=\"{html.escape(json.dumps(self.description()))}\" "
                f"style=\"max-width:100%\" src=\"data:image/png;base64,{image}\"/>")

    def description(self) -> dict:
        """What rebuilds this microsim as it stands: its class and parameters (the
        website makes the live widget from it, see ``book/_ext/live_microsims.py``)."""
        cls = type(self)
        return {"class": f"{cls.__module__}.{cls.__qualname__}", "values": self.state_values()}

    def state_values(self) -> dict:
        """The traits a user sets: parameters and switches (a subclass adds switches)."""
        return self.values()

    def alt_text(self) -> str:
        return repr(self)

    def _repr_mimebundle_(self, **kwargs):
        live = super()._repr_mimebundle_(**kwargs)      # anywidget: (data, metadata)
        data, metadata = live if isinstance(live, tuple) else (live, {})
        data = {**data, "text/plain": repr(self), "text/html": self.static_html()}
        return data, metadata
