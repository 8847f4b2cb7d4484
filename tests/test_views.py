"""The view layer every microsim shares: a PNG background with SVG layers stacked over it."""

import io
import re
import xml.etree.ElementTree as ET

import ipywidgets as widgets
import numpy as np
import pytest
import traitlets
from PIL import Image

from ctrlmodels.microsims import AnalogComparison, DCMotorSimulator, MSDSimulator, RLCExplorer
from ctrlmodels.microsims._view import svg_of

VIEWS = [RLCExplorer, MSDSimulator, DCMotorSimulator, AnalogComparison]
ANIMATED = [MSDSimulator, DCMotorSimulator, AnalogComparison]


def first_slider_moved(sim) -> dict:
    name, slider = next(iter(sim.sliders.items()))
    low, high = sim.RANGES[name]
    value = slider.value * sim.SLIDER_SCALE.get(name, 1.0)
    return {name: min(high, value * 1.05) if value > 0 else low + 0.1 * (high - low)}


def svgs(sim) -> list[str]:
    """The inline SVG layers of the view's HTML widget."""
    return re.findall(r"<svg .*?</svg>", sim.blitter.layers.value, re.S)


@pytest.mark.parametrize("view", VIEWS)
def test_plot_stacks_a_png_and_svg_layers_of_the_figure_size(view):
    sim = view()
    blitter = sim.blitter
    width, height = sim.fig.canvas.get_width_height()
    assert "microsim-plot" in blitter.widget._dom_classes
    assert blitter.widget.children == (blitter.background, blitter.layers)
    for layer in blitter.widget.children:
        assert (layer.layout.width, layer.layout.height) == (f"{width}px", f"{height}px")
        assert layer.layout.grid_area == "plot"            # one grid cell: stacked
    assert Image.open(io.BytesIO(blitter.background.value)).size == (width, height)
    layers = ET.fromstring(blitter.layers.value)
    assert layers.get("class") == "microsim-layers"
    assert len(svgs(sim)) == (2 if blitter.fast else 1)
    points = 72 / sim.fig.dpi
    for svg in layers:
        assert svg.tag.endswith("svg") and "position:absolute" in svg.get("style")
        assert svg.get("viewBox") == f"0 0 {width * points:g} {height * points:g}"
    assert "<style" not in blitter.layers.value      # inline, it would restyle the page's SVGs


@pytest.mark.parametrize("view", VIEWS)
def test_a_slider_move_sends_the_plot_in_one_message_before_the_readouts(view, monkeypatch):
    sim = view()
    sent = []
    monkeypatch.setattr(widgets.Widget, "send_state",
                        lambda self, key=None: sent.append(self), raising=True)
    before = svgs(sim)[0]
    sim.update(**first_slider_moved(sim))
    assert svgs(sim)[0] != before
    readouts = [getattr(sim, name) for name in sim.READOUTS]
    assert sent.count(sim.blitter.layers) == 1
    assert sent.index(sim.blitter.layers) < min(sent.index(r) for r in readouts if r in sent)


@pytest.mark.parametrize("view", ANIMATED)
def test_an_animation_frame_changes_only_the_moving_layer(view):
    sim = view()
    sim.show_frame(0)
    background, (curves, cursors) = sim.blitter.background.value, svgs(sim)
    sim.show_frame(sim.FRAMES // 2)
    assert sim.blitter.background.value == background
    assert svgs(sim)[0] == curves
    assert svgs(sim)[1] != cursors


def test_svg_layer_draws_the_curve_where_the_figure_does():
    sim = RLCExplorer()
    line = sim.lines["response"]
    path = next(g for g in ET.fromstring(svg_of(sim.fig, [line])).iter()
                if g.tag.endswith("path") and g.get("d", "").count("L") > 10)
    x0, y0 = map(float, re.match(r"M ([\d.]+) ([\d.]+)", path.get("d")).groups())
    # independently: data -> pixels at the figure's dpi, scaled to points, y measured downward
    px, py = line.axes.transData.transform((line.get_xdata()[0], line.get_ydata()[0]))
    scale = 72 / sim.fig.dpi
    assert (x0, y0) == pytest.approx((px * scale, (sim.fig.bbox.height - py) * scale), abs=0.01)


def test_background_leaves_the_animated_artists_out():
    sim = RLCExplorer()
    background = np.asarray(Image.open(io.BytesIO(sim.blitter.background.value)).convert("RGB"))
    full = np.asarray(Image.open(io.BytesIO(sim.blitter.png())).convert("RGB"))
    assert background.shape == full.shape
    differs = np.any(background != full, axis=2)
    # the response curve is missing from the background, and nothing else differs
    x, y = sim.lines["response"].axes.transData.transform(
        np.column_stack([sim.lines["response"].get_xdata(), sim.lines["response"].get_ydata()])
    )[len(sim.lines["response"].get_xdata()) // 2]
    row, column = round(sim.fig.bbox.height - y), round(x)
    assert differs[row - 2:row + 3, column - 2:column + 3].any()
    assert 0 < differs.mean() < 0.2


@pytest.mark.parametrize("view", [RLCExplorer, DCMotorSimulator])
def test_a_hidpi_screen_gets_a_background_with_its_pixel_ratio(view):
    sim = view()
    blitter = sim.blitter
    width, height = sim.fig.canvas.get_width_height()
    layers, layout = blitter.layers.value, blitter.background.layout.width
    blitter.layers.pixel_ratio = 2.0                 # what the browser of a HiDPI screen sets
    assert Image.open(io.BytesIO(blitter.background.value)).size == (2 * width, 2 * height)
    assert blitter.background.layout.width == layout == f"{width}px"    # same size on screen
    assert sim.fig.canvas.get_width_height() == (width, height)
    assert blitter.layers.value == layers
    sim.update(**first_slider_moved(sim))            # later redraws keep the ratio
    sim.blitter.full_redraw()
    assert Image.open(io.BytesIO(blitter.background.value)).size == (2 * width, 2 * height)
    with pytest.raises(traitlets.TraitError, match="pixel_ratio"):
        blitter.layers.pixel_ratio = 4.0
