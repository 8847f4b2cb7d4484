"""Pint quantities at the boundary: converted when they fit, refused when they would mislead."""

import math

import pint
import pytest

from ctrlmodels import MassSpringDamper, SeriesRLC

u = pint.get_application_registry()


def test_hertz_is_refused_for_an_angular_frequency():
    # pint treats the radian as dimensionless, so it would read 159 Hz as 159 rad/s
    with pytest.raises(ValueError, match=r"wn is in \[rad/s\], got 159 hertz"):
        SeriesRLC.from_wn_zeta(wn=159 * u.Hz, zeta=0.5, L=0.1)


def test_revolutions_per_minute_convert_to_rad_per_s():
    rlc = SeriesRLC.from_wn_zeta(wn=600 * u.rpm, zeta=0.5, L=0.1)
    assert rlc.wn == pytest.approx(600 * 2 * math.pi / 60, rel=1e-12)


def test_mixed_units_give_the_si_model():
    msd = MassSpringDamper(m=500 * u.g, b=2 * u("N*s/m"), k=0.2 * u("N/mm"))
    assert (msd.m, msd.b, msd.k) == pytest.approx((0.5, 2.0, 200.0))
    assert msd.wn == pytest.approx(math.sqrt(200 / 0.5))
