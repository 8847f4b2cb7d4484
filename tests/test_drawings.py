"""What the schematic pictures contain: teeth, labels, arms, the system boundary."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402
from matplotlib.patches import Circle, FancyArrowPatch, Polygon  # noqa: E402

from ctrlmodels import Lever, drawings  # noqa: E402


@pytest.fixture(autouse=True)
def close_figures():
    yield
    plt.close("all")


def texts(ax):
    return [t.get_text() for t in ax.texts]


def patch(ax, gid):
    (found,) = [p for p in ax.patches if p.get_gid() == gid]
    return found


@pytest.mark.parametrize("teeth", [(10, 30), (12, 18)])
def test_gear_pair_has_one_tooth_per_tooth_and_radii_in_their_ratio(teeth):
    ax = drawings.gear_pair(teeth=teeth)
    assert sum(isinstance(p, Polygon) for p in ax.patches) == sum(teeth)
    small, large = (p for p in ax.patches if isinstance(p, Circle))
    assert large.radius / small.radius == pytest.approx(teeth[1] / teeth[0], rel=1e-12)
    # the pitch circles touch: centres one sum of radii apart
    assert large.center[0] - small.center[0] == pytest.approx(small.radius + large.radius)
    assert {"$N_1$", "$N_2$", r"$\omega_1,\ \tau_1$", r"$\omega_2,\ \tau_2$"} <= set(texts(ax))


def test_gear_pair_turns_the_gears_opposite_ways():
    ax = drawings.gear_pair()
    arcs = [p for p in ax.patches if isinstance(p, FancyArrowPatch)]
    signs = sorted(float(str(p.get_connectionstyle().rad)) for p in arcs)
    assert signs == [-0.5, 0.5]


def test_gear_pair_rejects_too_few_teeth():
    with pytest.raises(ValueError, match="teeth must be >= 3"):
        drawings.gear_pair(teeth=(2, 30))


def test_two_stage_train_draws_each_gear_twice_its_radius_high_and_meshing():
    radii = (0.4, 1.2, 0.3, 1.2)
    ax = drawings.two_stage_gear_train(radii=radii)
    gears = [patch(ax, f"gear {n}") for n in (1, 2, 3, 4)]
    assert [g.get_height() for g in gears] == pytest.approx([2 * r for r in radii])
    centre = [g.get_y() + g.get_height() / 2 for g in gears]
    assert centre[1] - centre[0] == pytest.approx(radii[0] + radii[1])    # stage a meshes
    assert centre[2] - centre[3] == pytest.approx(radii[2] + radii[3])    # stage b meshes
    assert centre[1] == pytest.approx(centre[2])             # gears 2 and 3 share shaft 1
    assert {"motor", "load", "shaft 0", "shaft 1", "shaft 2", "$N_1$", "$N_4$",
            "stage a: $N_a = N_2/N_1$", "stage b: $N_b = N_4/N_3$"} <= set(texts(ax))


@pytest.mark.parametrize("kind, l_in, l_out, effort_x, pushes_down", [
    ("first", 0.9, 0.1, -0.9, True),         # effort across the fulcrum, pushing down
    ("second", 1.3, 0.4, 1.3, False),        # load between fulcrum and effort
    ("third", 0.04, 0.33, 0.04, False)])     # effort between fulcrum and load
def test_lever_puts_load_effort_and_fulcrum_where_its_class_says(kind, l_in, l_out, effort_x,
                                                                 pushes_down):
    lever = Lever(l_in=l_in, l_out=l_out, kind=kind)
    ax = drawings.lever(lever)
    load = patch(ax, "load")
    assert load.get_x() + load.get_width() / 2 == pytest.approx(l_out)
    fulcrum_tip = patch(ax, "fulcrum").get_xy()[0]
    assert fulcrum_tip[0] == 0
    effort = patch(ax, "effort")
    (x0, y0), (x1, y1) = effort._posA_posB
    assert x0 == x1 == pytest.approx(effort_x)
    assert (y1 < y0) == pushes_down
    assert {"load", "effort", "$l_{in}$", "$l_{out}$"} <= set(texts(ax))


def test_motor_driven_mass_boundary_holds_the_plant_and_not_the_disturbance():
    ax = drawings.motor_driven_mass()
    box = patch(ax, "boundary")
    assert box.get_linestyle() == "--"
    x0, y0 = box.get_xy()
    x1, y1 = x0 + box.get_width(), y0 + box.get_height()

    def inside(x, y):
        return x0 <= x <= x1 and y0 <= y <= y1

    for gid in ("motor", "gear 1", "gear 2", "pinion", "rack", "mass", "damper"):
        extent = patch(ax, gid).get_extents().transformed(ax.transData.inverted())
        assert inside(extent.x0, extent.y0) and inside(extent.x1, extent.y1), gid
    arrows = {a.get_gid(): a for a in ax.texts if a.get_gid()}
    assert not inside(*arrows["input"].xyann)                 # the input comes from outside
    assert inside(*arrows["input"].xy)
    assert not inside(*arrows["disturbance"].xyann)
    assert {"input $v_a$", "output $x$", "plant (system boundary)", "$m$", "$b$"} \
        <= set(texts(ax))


def test_mass_spring_damper_labels_its_three_elements_and_the_force():
    ax = drawings.mass_spring_damper(force="$F$")
    assert {"spring $k$", "damper $b$", "$m$", "$F$", "$x(t)$"} <= set(texts(ax))


def test_analog_trio_labels_each_element_with_its_counterpart():
    fig = drawings.analog_trio()
    mech, series, parallel = fig.axes
    assert {"spring $k$", "damper $b$", "$m$"} <= set(texts(mech))
    assert {"$R$ ↔ $b$", "$L$ ↔ $m$", "$C$ ↔ $1/k$", "$v_{in}$ ↔ $f$"} <= set(texts(series))
    assert {"$R$ ↔ $1/b$", "$L$ ↔ $1/k$", "$C$ ↔ $m$", "$i_s$ ↔ $f$"} <= set(texts(parallel))
    assert "series" in series.get_title() and "parallel" in parallel.get_title()


def test_each_damping_regime_has_its_own_line_style_beside_its_colour():
    regimes = ["overdamped", "critically damped", "underdamped", "undamped"]
    styles = [drawings.regime_style(r) for r in regimes]
    assert len({str(s["ls"]) for s in styles}) == 4          # told apart without colour
    assert len({s["color"] for s in styles}) == 4
    _, ax = plt.subplots()
    lines = [ax.plot([0, 1], [0, 1], **s)[0] for s in styles]
    assert len({str(line.get_linestyle()) + str(line._dash_pattern) for line in lines}) == 4


def test_regime_style_rejects_an_unknown_regime():
    with pytest.raises(ValueError, match="damping must be one of"):
        drawings.regime_style("wobbly")


def test_torsional_pendulum_has_two_masses_at_equal_distance_from_the_wire():
    ax = drawings.torsional_pendulum()
    masses = [p for p in ax.patches if p.get_gid() == "mass"]
    assert sorted(m.center[0] for m in masses) == pytest.approx([-1.6, 1.6])
    (wire,) = [line for line in ax.lines if line.get_gid() == "wire"]
    assert set(wire.get_xdata()) == {0}
    assert {"torsion wire $K$", "$r$", "damping $B$", r"$\theta,\ \tau$"} <= set(texts(ax))


@pytest.mark.parametrize("angle", [20.0, 35.0, 60.0])
def test_pendulum_rod_at_the_angle_and_restoring_force_along_the_swing(angle):
    import math

    ax = drawings.pendulum(angle_deg=angle)
    (rod,) = [line for line in ax.lines if line.get_gid() == "rod"]
    (x0, x1), (y0, y1) = rod.get_xdata(), rod.get_ydata()
    assert math.degrees(math.atan2(x1 - x0, y0 - y1)) == pytest.approx(angle)
    weight, restoring = patch(ax, "weight"), patch(ax, "restoring")
    (wx0, wy0), (wx1, wy1) = weight._posA_posB
    assert wx0 == wx1 and wy1 < wy0                          # mg points straight down
    (rx0, ry0), (rx1, ry1) = restoring._posA_posB
    along = (rx1 - rx0) * (x1 - x0) + (ry1 - ry0) * (y1 - y0)
    assert along == pytest.approx(0, abs=1e-12)              # perpendicular to the rod
    assert rx1 < rx0                                         # back towards the vertical
    # its length is mg sin(theta) on the scale where mg is 1.2
    length = math.hypot(rx1 - rx0, ry1 - ry0)
    assert length == pytest.approx(1.2 * math.sin(math.radians(angle)))


def test_pendulum_rejects_an_angle_it_cannot_draw():
    with pytest.raises(ValueError, match="angle_deg must be > 0 and < 90"):
        drawings.pendulum(angle_deg=95)


def test_dc_motor_labels_both_domains_and_the_coupling():
    ax = drawings.dc_motor()
    assert {"$v_a$", "$R_a$", "$L_a$", "$e_b = K_e\\omega$", "$i_a$", "$J$", "$B$",
            r"$\tau = K_t i_a$,  $\omega$"} <= set(texts(ax))
    rotor, friction = patch(ax, "rotor"), patch(ax, "friction")
    assert rotor.center[0] < friction.get_x()                # shaft: rotor, then friction


def test_liquid_tank_labels_inflow_outflow_and_the_outlet_law():
    ax = drawings.liquid_tank()
    assert {"area $A$", "$h$", "$q_{in}$", "outlet $R$", "$q_{out} = h/R$"} <= set(texts(ax))
    liquid, valve = patch(ax, "liquid"), patch(ax, "valve")
    assert valve.get_xy()[:, 0].min() > liquid.get_x() + liquid.get_width()   # outside


def test_thermal_mass_has_heat_in_and_losses_out():
    ax = drawings.thermal_mass()
    body = patch(ax, "body")
    right = body.get_x() + body.get_width()
    heating = patch(ax, "heating")
    assert heating._posA_posB[1][0] <= body.get_x()          # arrives at the body's left
    losses = [p for p in ax.patches if p.get_gid() == "loss"]
    assert len(losses) == 3 and all(p._posA_posB[0][0] >= right for p in losses)
    assert {"$q_{in}$", "$T$, $C_{th}$", "$(T - T_{amb})/R_{th}$"} <= set(texts(ax))


def test_inverting_stage_puts_each_element_where_it_is_asked():
    ax = drawings.inverting_stage("Active low-pass filter", [("resistor", "$R_{in}$")],
                                  [("resistor", "$R_f$"), ("capacitor", "$C_f$")])
    labels = {t.get_text(): t.get_position() for t in ax.texts}
    assert {"$R_{in}$", "$R_f$", "$C_f$", "$v_{in}$", "$v_{out}$"} <= set(labels)
    # v_in on the left, v_out on the right, the input element between v_in and the op-amp,
    # the two feedback branches one above the other, above the input element
    assert labels["$v_{in}$"][0] < labels["$R_{in}$"][0] < labels["$v_{out}$"][0]
    assert labels["$R_{in}$"][1] < labels["$R_f$"][1] < labels["$C_f$"][1]
    assert ax.get_title() == "Active low-pass filter"


def test_inverting_stage_rejects_an_unknown_element():
    with pytest.raises(ValueError, match="element kind must be one of"):
        drawings.inverting_stage("x", [("memristor", "$M$")], [("resistor", "$R$")])



def polarity(ax, label):
    """Positions of the "+" and the "−" nearest the voltage label ``label``."""
    (x, y), = [t.get_position() for t in ax.texts if t.get_text() == label]

    def nearest(sign):
        return min((t.get_position() for t in ax.texts if t.get_text() == sign),
                   key=lambda p: (p[0] - x) ** 2 + (p[1] - y) ** 2)

    return nearest("+"), nearest("−")


def test_rc_circuit_marks_v_r_along_r_and_the_output_v_c_across_c():
    ax = drawings.rc_circuit()
    labels = {t.get_text(): t.get_position() for t in ax.texts}
    assert {"$v_{in}$", "$R$", "$v_R$", "$C$", "$v_C$"} <= set(labels)
    (source,) = [p for p in ax.patches if isinstance(p, Circle)]    # one voltage source
    assert labels["$v_{in}$"][0] < source.center[0] < labels["$R$"][0]
    # R along the top, C down the right side with v_C outside the loop
    assert labels["$R$"][1] > labels["$C$"][1]
    assert labels["$R$"][0] < labels["$C$"][0] < labels["$v_C$"][0]
    assert texts(ax).count("+") == texts(ax).count("−") == 2        # v_R and v_C only
    plus, minus = polarity(ax, "$v_C$")
    assert plus[1] > labels["$v_C$"][1] > minus[1]                  # + at the top
    plus, minus = polarity(ax, "$v_R$")
    assert plus[0] < labels["$v_R$"][0] < minus[0]                  # + on the source's side
    assert ax.get_title() == "Series RC circuit, output $v_C$"


def test_rl_circuit_marks_v_l_along_l_and_the_output_v_r_across_r():
    ax = drawings.rl_circuit()
    labels = {t.get_text(): t.get_position() for t in ax.texts}
    assert {"$v_{in}$", "$L$", "$v_L$", "$R$", "$v_R$"} <= set(labels)
    assert sum(isinstance(p, Circle) for p in ax.patches) == 1
    assert labels["$L$"][1] > labels["$R$"][1]                      # L on top, R on the right
    assert labels["$L$"][0] < labels["$R$"][0] < labels["$v_R$"][0]
    assert texts(ax).count("+") == texts(ax).count("−") == 2
    plus, minus = polarity(ax, "$v_R$")
    assert plus[1] > labels["$v_R$"][1] > minus[1]
    plus, minus = polarity(ax, "$v_L$")
    assert plus[0] < labels["$v_L$"][0] < minus[0]
    assert ax.get_title() == "Series RL circuit, output $v_R$"


def test_series_rlc_goes_r_l_c_round_the_loop_and_marks_the_output_v_c():
    ax = drawings.series_rlc()
    labels = {t.get_text(): t.get_position() for t in ax.texts}
    assert {"$v_{in}$", "$R$", "$L$", "$C$", "$v_C$"} <= set(labels)
    assert sum(isinstance(p, Circle) for p in ax.patches) == 1
    # clockwise from the source: R on top, L on the right, C along the bottom
    assert labels["$R$"][1] > labels["$L$"][1] > labels["$C$"][1]
    assert labels["$L$"][0] > labels["$R$"][0]
    assert labels["$C$"][1] < labels["$v_C$"][1] < labels["$L$"][1]
    assert texts(ax).count("+") == texts(ax).count("−") == 1        # only the output
    plus, minus = polarity(ax, "$v_C$")
    assert minus[0] < labels["$v_C$"][0] < plus[0]                  # + on the inductor's side
    assert ax.get_title() == "Series RLC circuit, output $v_C$"


@pytest.mark.parametrize("name", ["rc_circuit", "rl_circuit", "series_rlc"])
def test_circuit_drawings_draw_into_a_given_axes_with_the_given_title(name):
    _, ax = plt.subplots()
    assert getattr(drawings, name)(ax, title="") is ax
    assert ax.get_title() == "" and ax.texts
