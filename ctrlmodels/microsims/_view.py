"""Pieces every microsim view shares: the figure, fast redraws, the static picture.

A view draws its static parts once and marks the parts that change as
*animated*.  In the browser the figure is a PNG of the static parts, sent
again only when the axes change, with the animated artists stacked over it as
inline SVG in one widget (:class:`PlotLayers`).  A slider move or an animation
frame sends only that SVG (a few kB, rendered by matplotlib in about a
millisecond), in one message, instead of a whole PNG frame through ipympl's
canvas protocol.

After a slider move the kernel also draws the next step of that slider either
way (its *look-ahead*) and sends the two pictures with their readouts; the
browser shows one of them as soon as the slider takes one more step, without
the round trip to the kernel (see ``plot_layers.js``).
"""

from __future__ import annotations

import base64
import contextlib
import functools
import io
import math
import re
import struct
import zlib
from pathlib import Path

import anywidget
import ipywidgets as widgets
import matplotlib
import numpy as np
import traitlets
from matplotlib.animation import FuncAnimation
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.backends.backend_svg import RendererSVG
from matplotlib.figure import Figure


def fast_png(rgba: np.ndarray, level: int = 1) -> bytes:
    """Encode an (h, w, 4) uint8 array as PNG: no row filters, fast zlib.

    About twice as fast as Pillow's default for the plot's background, mostly
    white; the file is larger, which on a local connection costs less than the
    encoding saves.
    """
    h, w, _ = rgba.shape
    raw = np.zeros((h, 1 + 4 * w), np.uint8)       # a 0 byte (no filter) before each row
    raw[:, 1:] = rgba.reshape(h, -1)

    def chunk(tag: bytes, data: bytes) -> bytes:
        return (struct.pack(">I", len(data)) + tag + data
                + struct.pack(">I", zlib.crc32(tag + data)))

    header = struct.pack(">IIBBBBB", w, h, 8, 6, 0, 0, 0)   # 8-bit RGBA
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header)
            + chunk(b"IDAT", zlib.compress(raw, level)) + chunk(b"IEND", b""))


REGIME_COLORS = {"overdamped": "#1f77b4", "critically damped": "#2ca02c",
                 "underdamped": "#ff7f0e", "undamped": "#d62728"}


def new_figure(figsize) -> Figure:
    """An opaque figure outside pyplot's state, on an Agg canvas, ``figsize`` in inches."""
    fig = Figure(figsize=figsize, dpi=100, layout=None, facecolor="white")
    fig.patch.set_alpha(1.0)
    FigureCanvasAgg(fig)
    return fig


_SVG_METADATA = {"Creator": None, "Date": None, "Format": None, "Type": None}


@contextlib.contextmanager
def _fixed_svg_salt():
    """matplotlib's ``svg.hashsalt`` fixed for a while: one key set and put back, about
    1 µs, where ``rc_context`` copies every rcParam (about 0.16 ms, on each slider move)."""
    rc = matplotlib.rcParams
    salt = rc["svg.hashsalt"]
    rc["svg.hashsalt"] = "ctrlmodels"
    try:
        yield
    finally:
        rc["svg.hashsalt"] = salt
_SVG_STYLE = re.compile(r"\s*<style[^>]*>.*?</style>", re.S)


def svg_of(fig: Figure, artists) -> str:
    """The visible ``artists`` of ``fig`` alone, as an inline ``<svg>`` of the whole figure.

    Drawn at 72 dpi as matplotlib's SVG backend does, so line widths and font
    sizes (in points) keep their proportions when it is shown at the figure's
    pixel size.  The XML prologue is dropped, and the backend's global ``<style>``
    (which, inline in a page, would restyle every SVG of the page) becomes the
    root element's own style.  Clip paths are named by a hash of their content
    with a fixed salt, so the same picture is the same text: the browser then
    recognizes the kernel's picture of a step it already showed from the look-ahead.
    """
    buffer = io.StringIO()
    dpi = fig.dpi
    fig.dpi = 72
    try:
        with _fixed_svg_salt():
            renderer = RendererSVG(fig.bbox.width, fig.bbox.height, buffer,
                                   metadata=_SVG_METADATA)
            for artist in artists:
                if artist.get_visible() and (artist.axes is None or artist.axes.get_visible()):
                    artist.draw(renderer)
            renderer.finalize()
    finally:
        fig.dpi = dpi
    svg = buffer.getvalue()
    svg = svg[svg.index("<svg"):]
    svg = _SVG_STYLE.sub("", svg, count=1)
    return svg.replace("<svg ", "<svg style='position:absolute;left:0;top:0;width:100%;"
                       "height:100%;stroke-linejoin:round;stroke-linecap:butt' ", 1)


class PlotLayers(anywidget.AnyWidget):
    """The SVG layers of a plot (``value``, HTML), with the kernel's look-ahead.

    ``ahead`` is ``None`` or ``{"base": ..., "steps": [...]}``: for the picture
    and readouts shown (``base``, the layers' HTML followed by the readouts'),
    the pictures one step of a slider away, each
    ``{"slider": index in sliders, "value": slider value, "layers": HTML,
    "readouts": [HTML, ...]}``.  ``sliders`` and ``readouts`` are the widgets
    these refer to.  The browser shows a step when its slider reaches that
    value while the base is still what the kernel shows.  ``pixel_ratio`` is the
    screen's device pixels per CSS pixel, 1 to 3, which the browser sets: the
    background is drawn at that resolution.
    """

    _esm = Path(__file__).with_name("plot_layers.js")
    value = traitlets.Unicode("").tag(sync=True)
    pixel_ratio = traitlets.Float(1.0, min=1.0, max=3.0).tag(sync=True)
    ahead = traitlets.Dict(allow_none=True, default_value=None).tag(sync=True)
    sliders = traitlets.List(traitlets.Instance(widgets.Widget)).tag(
        sync=True, **widgets.widget_serialization)
    readouts = traitlets.List(traitlets.Instance(widgets.Widget)).tag(
        sync=True, **widgets.widget_serialization)


class NewAxesError(Exception):
    """A look-ahead step that would change the axes (a new background): not drawn ahead."""


class Blitter:
    """Shows a figure as a PNG with SVG layers over it, redrawing only what moved.

    ``artists`` change when a parameter changes (response curves); ``fast``
    ones change on every animation frame too (cursors, the moving drawing).
    ``widget`` stacks two widgets of the figure's size: the rest of the figure
    as a PNG image (sent again only by :meth:`full_redraw`), and the
    :class:`PlotLayers` holding the curves and the fast artists as inline SVG.
    A slider move or an animation frame sends those layers alone, in one
    message, and the browser shows them as soon as they arrive (no image to
    fetch and decode).  While ``looking_ahead``, nothing is shown and a change
    of axes raises :class:`NewAxesError`; while ``putting_back`` (the artists
    after a look-ahead) nothing is rendered either.
    """

    looking_ahead = putting_back = False

    def __init__(self, fig: Figure, artists, fast=()):
        self.fig = fig
        self.slow, self.fast = list(artists), list(fast)
        self.artists = self.slow + self.fast
        for artist in self.artists:
            artist.set_animated(True)
        width, height = (f"{round(v)}px" for v in fig.canvas.get_width_height())
        # contain: the browser lays out and paints the new layers without the page around
        self._box = (f"position:relative;width:{width};height:{height};overflow:hidden;"
                     "contain:strict")

        def cell():
            return widgets.Layout(width=width, height=height, grid_area="plot", margin="0")

        self.background = widgets.Image(format="png", layout=cell())
        self.layers = PlotLayers(layout=cell())
        # a HiDPI screen: the background again, sharp (the SVG layers are sharp anyway)
        self.layers.observe(lambda _: self.full_redraw(), names="pixel_ratio")
        self.widget = widgets.GridBox(
            [self.background, self.layers],
            layout=widgets.Layout(grid_template_areas='"plot"', width=width, height=height))
        self.widget.add_class("microsim-plot")
        self._curves_svg = ""

    def new_axes(self) -> None:
        """Say that the axes are about to change: a look-ahead stops here."""
        if self.looking_ahead:
            raise NewAxesError

    def full_redraw(self):
        """Render everything again (after limits, ticks or visibility change); the
        background at the screen's pixel ratio (``layers.pixel_ratio``)."""
        self.new_axes()
        self.layers.ahead = None                # drawn over the old background
        dpi = self.fig.dpi
        self.fig.dpi = dpi * self.layers.pixel_ratio
        try:
            self.fig.canvas.draw()              # Agg leaves the animated artists out
            self.background.value = fast_png(np.asarray(self.fig.canvas.buffer_rgba()))
        finally:
            self.fig.dpi = dpi
        self.update()

    def update(self, frame_only: bool = False):
        """Show the current state of the animated artists; with ``frame_only`` the
        curves are taken as unchanged since the last update."""
        if self.putting_back:
            return
        if not self.background.value:
            self.full_redraw()                  # the first picture: background and layers
            return
        if not frame_only or not self._curves_svg:
            self._curves_svg = svg_of(self.fig, self.slow)
        fast = svg_of(self.fig, self.fast) if self.fast else ""
        self.layers.value = (f"<div class='microsim-layers' style='{self._box}'>"
                             f"{self._curves_svg}{fast}</div>")

    def png(self) -> bytes:
        """The whole figure, animated artists included, as PNG bytes."""
        for artist in self.artists:
            artist.set_animated(False)
        try:
            buffer = io.BytesIO()
            self.fig.savefig(buffer, format="png")
        finally:
            for artist in self.artists:
                artist.set_animated(True)
        return buffer.getvalue()


class _Held:
    """Stands in for an HTML widget while a view draws ahead: keeps its value, sends nothing."""

    value = ""

    def hold_sync(self):
        return contextlib.nullcontext()


def slider_steps(slider) -> list[float]:
    """The slider's values one step below and above its value, those within its range."""
    if isinstance(slider, widgets.FloatLogSlider):
        exponent = math.log(slider.value, slider.base)
        values = [slider.base ** (exponent + d) for d in (-slider.step, slider.step)]
        low, high = slider.base ** slider.min, slider.base ** slider.max
    else:
        values = [slider.value - slider.step, slider.value + slider.step]
        low, high = slider.min, slider.max
    slack = 1e-9 * (high - low)
    return [v for v in values if low - slack <= v <= high + slack]


def steps_apart(slider, old: float, new: float) -> float:
    """How many of the slider's steps lie between two of its values (log sliders: in
    the exponent); whole numbers up to rounding are rounded."""
    if isinstance(slider, widgets.FloatLogSlider):
        old, new = math.log(old, slider.base), math.log(new, slider.base)
    steps = abs(new - old) / slider.step
    return round(steps) if abs(steps - round(steps)) < 1e-6 else steps


def log_slider(description: str, value: float, low: float, high: float,
               fmt: str = ".3g", steps_per_decade: int = 50) -> widgets.FloatLogSlider:
    """A logarithmic slider from ``low`` to ``high`` (values in the label's unit)."""
    return widgets.FloatLogSlider(
        value=value, base=10, min=math.log10(low), max=math.log10(high),
        step=1 / steps_per_decade, description=description, readout_format=fmt,
        continuous_update=True, style={"description_width": "initial"},
        layout=widgets.Layout(width="330px"))


NICE_MANTISSAS = (1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 8, 10)


def nice_ceiling(x: float) -> float:
    """The smallest round number (1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 8 times 10^k) >= x > 0."""
    exponent = math.floor(math.log10(x))
    for mantissa in NICE_MANTISSAS:
        candidate = mantissa * 10.0**exponent
        if candidate >= x * (1 - 1e-12):
            return candidate
    return 10.0 ** (exponent + 1)


def keep_or_rescale(current: float | None, needed: float, slack: float = 3.0) -> float:
    """Keep an axis limit while it holds ``needed`` with at most ``slack`` times to spare,
    else the next round number: a dragged slider then rarely rescales (redraws) the axes."""
    if current is not None and needed <= current <= slack * needed:
        return current
    return nice_ceiling(needed)


def time_unit(span: float) -> tuple[float, str]:
    """(scale, label) to show times up to ``span`` [s] in s, ms or µs."""
    if span <= 2e-3:
        return 1e-6, "µs"
    if span <= 2:
        return 1e-3, "ms"
    return 1.0, "s"


LIVE_NOTE = ("Drawn without a kernel, at the settings this cell starts with. To move the "
             "sliders, run the notebook: locally with <code>python3 run.py lab</code>, or online "
             "with the launch button (Binder, Colab, JupyterHub) at the top of the page.")


_ANIMATION_ICONS = {"fa-fast-backward": "⇤", "fa-step-backward": "←",    # in common fonts
                    "fa-play fa-flip-horizontal": "◀", "fa-pause": "‖", "fa-play": "▶",
                    "fa-step-forward": "→", "fa-fast-forward": "⇥", "fa-minus": "−",
                    "fa-plus": "+"}


def kernel_free_animation(fig: Figure, draw, frames: int, interval_ms: int = 80) -> str:
    """``draw(n)`` over ``frames`` frames as matplotlib's self-contained JavaScript player.

    matplotlib's player takes its button icons from Font Awesome on a CDN; here they
    are Unicode symbols, so the page loads nothing from elsewhere and works offline.
    """
    html = FuncAnimation(fig, draw, frames=frames, interval=interval_ms).to_jshtml(
        default_mode="loop")
    html = re.sub(r"<link[^>]*font-awesome[^>]*>", "", html)
    return re.sub(r'<i class="fa ([a-z -]+)"></i>',
                  lambda m: _ANIMATION_ICONS.get(m.group(1), m.group(0)), html)


def static_panel(png: bytes, *html_parts: str) -> str:
    """A kernel-free rendering of a microsim: the figure beside its panels."""
    image = base64.b64encode(png).decode("ascii")
    side = "".join(html_parts)
    return ("<div style='display:flex;flex-wrap:wrap;gap:12px;align-items:flex-start'>"
            "<img alt='microsim figure' style='max-width:100%' "
            f"src='data:image/png;base64,{image}'/><div>{side}</div></div>")


def html_table(rows) -> str:
    """(label, value) rows as a small HTML table; values sit in ``td.readout`` cells."""
    body = "".join(f"<tr><td style='padding-right:1em'>{k}</td><td class='readout'>{v}</td></tr>"
                   for k, v in rows)
    return f"<table style='font-size:13px'>{body}</table>"


_PREFIXES = ((1e6, "M"), (1e3, "k"), (1.0, ""), (1e-3, "m"), (1e-6, "µ"), (1e-9, "n"))


def eng(value: float, unit: str) -> str:
    """``1e-5, "F"`` -> ``"10 µF"``: three significant figures with an SI prefix."""
    if not math.isfinite(value):
        return "∞"
    for factor, prefix in _PREFIXES:
        if abs(value) >= factor:
            return f"{value / factor:.3g} {prefix}{unit}"
    return f"{value:.3g} {unit}"


def plot_first(redraw):
    """Decorate a view's redraw so that the browser gets the new plot before the
    new readouts: the plot is what a student watches while dragging a slider."""
    @functools.wraps(redraw)
    def wrapper(self, *args, **kwargs):
        with self.holding_readouts():
            return redraw(self, *args, **kwargs)
    return wrapper


class MicrosimView:
    """What every microsim view shares: driving sliders from code, range checks,
    the animation player and the display bundle (live widget + kernel-free HTML).

    A subclass sets ``RANGES`` (name -> (low, high) in SI units) and
    ``self.sliders``, calls :meth:`_watch_sliders` once its figure is drawn, and
    defines ``_render_values(values)`` (draw the sliders' ``values``, SI units),
    ``widget`` and ``static_html()``.  ``SLIDER_SCALE`` maps a name to the factor
    between SI and the slider's unit.  ``READOUTS`` name the HTML widgets the
    drawing sets besides the plot.
    """

    RANGES: dict[str, tuple[float, float]] = {}
    SLIDER_SCALE: dict[str, float] = {}
    READOUTS: tuple[str, ...] = ()      # names of the widgets that show readouts
    _held = False

    def holding_readouts(self) -> contextlib.ExitStack:
        """Hold the readouts' messages to the browser until the plot's have gone."""
        stack = contextlib.ExitStack()
        for name in self.READOUTS:
            stack.enter_context(getattr(self, name).hold_sync())
        return stack

    def check_range(self, name: str, value: float) -> None:
        """Refuse a value outside the slider's range, naming control, range and value."""
        if name not in self.RANGES:
            raise TypeError(f"update() takes {', '.join(self.RANGES)}; got {name!r}")
        low, high = self.RANGES[name]
        if not low * (1 - 1e-9) <= value <= high * (1 + 1e-9):
            raise ValueError(f"{name} must be between {low:g} and {high:g} on this microsim, "
                             f"got {value!r}")

    def update(self, **values: float) -> None:
        """Move sliders from code, in SI units, then redraw once."""
        for name, value in values.items():
            self.check_range(name, value)
        self.blitter.layers.ahead = None    # else the browser would draw ahead of each slider
        self._held = True
        try:
            for name, value in values.items():
                self.sliders[name].value = value / self.SLIDER_SCALE.get(name, 1.0)
        finally:
            self._held = False
        self._render_values(self.slider_values())

    def _watch_sliders(self) -> None:
        """Redraw on every slider move, then draw that slider's next steps ahead."""
        layers = self.blitter.layers
        layers.sliders = list(self.sliders.values())
        layers.readouts = [getattr(self, name) for name in self.READOUTS]
        for slider in self.sliders.values():
            slider.observe(self._moved, names="value")

    def _moved(self, change) -> None:
        if self._held:
            return
        self._render_values(self.slider_values())
        slider = change["owner"]
        if steps_apart(slider, change["old"], change["new"]) == 1:   # likely one more
            self.look_ahead(next(n for n, s in self.sliders.items() if s is slider))

    def look_ahead(self, name: str) -> list[dict]:
        """Draw one step of slider ``name`` either way without showing it; send both
        pictures and their readouts to the browser (``PlotLayers.ahead``) and return
        the steps.  A step that would change the axes is left out."""
        slider = self.sliders[name]
        current = self.slider_values()
        shown = {obj: dict(obj.__dict__) for obj in (self, self.blitter)}

        def restore():
            for obj, state in shown.items():
                obj.__dict__.clear()
                obj.__dict__.update(state)

        def draw(values: dict[str, float], picture: bool = True) -> tuple[str, list[str]]:
            restore()    # the state as shown, with stand-ins that keep what is drawn, send nothing
            self.blitter.layers = _Held()
            for readout in self.READOUTS:
                setattr(self, readout, _Held())
            self.blitter.looking_ahead = True
            self.blitter.putting_back = not picture
            self._render_values(values)
            return self.blitter.layers.value, [getattr(self, r).value for r in self.READOUTS]

        steps = []
        try:
            for value in slider_steps(slider):
                try:
                    layers, readouts = draw({**current,
                                             name: value * self.SLIDER_SCALE.get(name, 1.0)})
                except NewAxesError:
                    continue
                steps.append({"slider": list(self.sliders).index(name), "value": value,
                              "layers": layers, "readouts": readouts})
            draw(current, picture=False)     # the artists back to the picture shown
        finally:
            restore()
        layers = self.blitter.layers
        base = layers.value + "".join(getattr(self, r).value for r in self.READOUTS)
        layers.ahead = {"base": base, "steps": steps}
        return steps

    def slider_values(self) -> dict[str, float]:
        """The sliders' values in SI units."""
        return {name: slider.value * self.SLIDER_SCALE.get(name, 1.0)
                for name, slider in self.sliders.items()}

    FRAMES = 121          # animation frames over the plotted span (animated microsims)

    def _make_player(self) -> None:
        """A Play control and a frame slider, linked in the browser, showing frames."""
        self.play = widgets.Play(min=0, max=self.FRAMES - 1, interval=40, description="Play")
        self.frame_slider = widgets.IntSlider(min=0, max=self.FRAMES - 1, description="frame",
                                              readout=False)
        widgets.jslink((self.play, "value"), (self.frame_slider, "value"))
        self.frame_slider.observe(lambda change: self.show_frame(change["new"]), names="value")

    def _start(self, name: str, value: str, allowed) -> None:
        """A button's excitation: set attribute ``name`` to ``value`` (one of
        ``allowed``), draw the response from rest and play it from the start."""
        if value not in allowed:
            raise ValueError(f"{name} must be one of {', '.join(allowed)}, got {value!r}")
        setattr(self, name, value)
        self.frame = 0
        self._render_values(self.slider_values())
        self._play_from_start()

    def _play_from_start(self, playing: bool = True) -> None:
        self.play.playing = False
        self.play.value = 0
        self.play.playing = playing

    def frame_index(self, frame: int) -> int:
        """The sample of the response shown at animation frame ``frame``."""
        return round(frame * (len(self.response_data.timepts) - 1) / (self.FRAMES - 1))

    def show_frame(self, frame: int) -> None:
        """Show the drawing and the time cursors at animation frame ``frame``."""
        if not 0 <= frame < self.FRAMES:
            raise ValueError(f"frame must be between 0 and {self.FRAMES - 1}, got {frame!r}")
        self.frame = frame
        with self.holding_readouts():
            self._place(frame)
            self.blitter.update(frame_only=True)

    def _repr_mimebundle_(self, **kwargs):
        static = (f"<div class='microsim-static'>{self.static_html()}"
                  f"<p class='microsim-live-note' style='font-size:13px'>{LIVE_NOTE}</p></div>")
        bundle = {"text/plain": repr(self), "text/html": static}
        live = self.widget._repr_mimebundle_(**kwargs)
        bundle.update({k: v for k, v in live.items() if k != "text/plain"})
        return bundle


def float_slider(description: str, value: float, low: float, high: float, step: float,
                 fmt: str = ".2f") -> widgets.FloatSlider:
    """A linear slider from ``low`` to ``high`` (values in the label's unit)."""
    return widgets.FloatSlider(value=value, min=low, max=high, step=step, readout_format=fmt,
                               description=description, continuous_update=True,
                               style={"description_width": "initial"},
                               layout=widgets.Layout(width="330px"))


def side_by_side(*children: widgets.Widget) -> widgets.Box:
    """A row that wraps when the notebook is too narrow, instead of squeezing the figure."""
    return widgets.HBox(list(children), layout=widgets.Layout(flex_flow="row wrap",
                                                               align_items="flex-start"))
