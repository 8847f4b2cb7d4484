"""What every microsim view owes the browser (found missing once in a real JupyterLab)."""

import pytest

from ctrlmodels.microsims import AnalogComparison, DCMotorSimulator, MSDSimulator, RLCExplorer


@pytest.mark.parametrize("view", [RLCExplorer, MSDSimulator, DCMotorSimulator, AnalogComparison])
def test_canvas_tells_the_browser_its_size(view):
    # ipympl sizes the canvas from _size, which it sets itself only when the canvas is
    # displayed alone; inside a widget box a zero size shows a figure 0 px high
    sim = view()
    width, height = sim.fig.get_size_inches() * sim.fig.dpi
    assert sim.fig.canvas._size == pytest.approx((width, height))
    assert sim.fig.canvas in sim.widget.children or any(
        sim.fig.canvas in getattr(child, "children", ()) for child in sim.widget.children)


@pytest.mark.parametrize("view", [RLCExplorer, MSDSimulator, DCMotorSimulator, AnalogComparison])
def test_first_picture_for_the_browser_is_a_data_url(view):
    # the browser starts from _data_url; without the prefix its image is broken and
    # the diff frames that follow land on an empty canvas
    sim = view()
    sim.update(**{name: slider.value * sim.SLIDER_SCALE.get(name, 1.0)
                  for name, slider in list(sim.sliders.items())[:1]})
    assert sim.fig.canvas._data_url.startswith("data:image/png;base64,")
