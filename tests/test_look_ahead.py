"""The look-ahead: after a one-step slider move a microsim draws the next step either way.

The browser shows a step drawn ahead instead of waiting for the kernel's picture, so
each step must be exactly what the kernel draws when the slider gets there, and
drawing it must leave what is shown untouched and send nothing but the steps.
"""

import ipywidgets as widgets
import pytest

from ctrlmodels.microsims import AnalogComparison, DCMotorSimulator, MSDSimulator, RLCExplorer
from ctrlmodels.microsims._view import slider_steps, steps_apart

# (view, slider moved, a value in slider units where both neighbours keep the axes)
CASES = [(RLCExplorer, "R", 110.0), (RLCExplorer, "C", 12.0), (MSDSimulator, "k", 23.0),
         (MSDSimulator, "m", 1.3), (DCMotorSimulator, "Kt", 0.05),
         (AnalogComparison, "zeta", 0.33), (AnalogComparison, "wn", 12.0)]


def shown(sim) -> tuple:
    """What the browser shows: the plot's background and layers, and the readouts."""
    return (sim.blitter.background.value, sim.blitter.layers.value,
            *(getattr(sim, name).value for name in sim.READOUTS))


def one_step_move(sim, name: str, value: float) -> None:
    """Put slider ``name`` at ``value``, then move it one step up as the browser would."""
    slider = sim.sliders[name]
    slider.value = value
    slider.value = slider_steps(slider)[-1]


@pytest.mark.parametrize(("view", "name", "value"), CASES)
def test_each_step_drawn_ahead_is_what_the_kernel_draws_there(view, name, value):
    sim = view()
    one_step_move(sim, name, value)
    ahead = sim.blitter.layers.ahead
    assert ahead["base"] == "".join(shown(sim)[1:])
    steps = ahead["steps"]
    assert [step["value"] for step in steps] == slider_steps(sim.sliders[name])
    assert len(steps) == 2
    here = sim.sliders[name].value
    for step in steps:
        assert step["slider"] == list(sim.sliders).index(name)
        sim.sliders[name].value = step["value"]          # the kernel draws it itself
        assert step["layers"] == sim.blitter.layers.value
        assert step["readouts"] == [getattr(sim, r).value for r in sim.READOUTS]
        assert step["layers"] != ahead["base"][:len(step["layers"])]   # a new picture
        sim.sliders[name].value = here


@pytest.mark.parametrize(("view", "name", "value"), CASES[::2])
def test_drawing_ahead_changes_nothing_shown_and_sends_only_the_steps(view, name, value,
                                                                      monkeypatch):
    sim = view()
    one_step_move(sim, name, value)
    before, readouts, data = shown(sim), sim.readouts, sim.response_data
    sent = []
    monkeypatch.setattr(widgets.Widget, "send_state",
                        lambda self, key=None: sent.append((self, key)), raising=True)
    sim.blitter.layers.ahead = None
    sent.clear()
    sim.look_ahead(name)
    assert sent == [(sim.blitter.layers, "ahead")]
    assert shown(sim) == before
    assert repr(sim.readouts) == repr(readouts)
    assert sim.response_data is data
    sim.blitter.update()                 # drawn again from the artists: they are as shown
    assert shown(sim) == before


def test_a_step_that_needs_new_axes_is_left_out():
    sim = RLCExplorer()                  # at 100 Ω one step down needs a longer time axis
    background = sim.blitter.background.value
    steps = sim.look_ahead("R")
    assert [step["value"] for step in steps] == [slider_steps(sim.sliders["R"])[1]]
    assert sim.blitter.background.value == background
    sim.sliders["R"].value = slider_steps(sim.sliders["R"])[0]      # the kernel redraws all
    assert sim.blitter.background.value != background


def test_only_a_one_step_move_draws_ahead_and_code_or_new_axes_forget_it():
    sim = MSDSimulator()
    slider = sim.sliders["k"]
    slider.value = slider.value + 5 * slider.step                   # a jump: nothing ahead
    assert sim.blitter.layers.ahead is None
    slider.value = slider.value + slider.step
    assert len(sim.blitter.layers.ahead["steps"]) == 2
    sim.update(k=30.0)                   # from code: the browser must wait for the kernel
    assert sim.blitter.layers.ahead is None
    slider.value = slider.value + slider.step
    assert sim.blitter.layers.ahead is not None
    sim.blitter.full_redraw()            # a new background: steps drawn over the old one
    assert sim.blitter.layers.ahead is None


def test_the_browser_gets_the_sliders_and_readouts_the_steps_refer_to():
    sim = RLCExplorer()
    layers = sim.blitter.layers
    assert layers.sliders == list(sim.sliders.values())
    assert layers.readouts == [sim.schematic_html, sim.readout_html]
    state = layers.get_state()
    assert state["sliders"] == [f"IPY_MODEL_{s.model_id}" for s in sim.sliders.values()]


def test_slider_steps_stay_in_range_and_count_steps():
    sim = RLCExplorer(R=1000.0)
    r = sim.sliders["R"]                                 # log slider: steps of 1/50 decade
    assert slider_steps(r) == [pytest.approx(10 ** (3 - 0.02))]
    assert steps_apart(r, 100.0, 10 ** 2.02) == 1
    assert steps_apart(r, 100.0, 10 ** 2.1) == 5
    k = MSDSimulator().sliders["k"]                      # linear slider
    k.value = k.min
    assert slider_steps(k) == [k.min + k.step]
    assert steps_apart(k, 20.0, 21.0) == 1 and steps_apart(k, 20.0, 20.5) == 0.5
