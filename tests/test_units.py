"""Pint quantities at the boundary: converted when they fit, refused when they would mislead."""

import json
import math
import os
import subprocess
import sys

import pint
import pytest

from ctrlmodels import MassSpringDamper, SeriesRLC
from ctrlmodels._private import private_folder
from ctrlmodels.exercises import _units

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


# ---------------------------------------------------------------- pint's cache of its registry

REGISTRY_FROM_CACHE = """
import json, time
from ctrlmodels.exercises import _units
start = time.perf_counter()
ureg = _units.registry()
rpm = ureg.Quantity(600, "rpm").to("rad/s").magnitude
print(json.dumps([str(ureg.get().cache_folder), rpm, time.perf_counter() - start]))
"""


def registry_in_a_fresh_python(cache: str | None, pint_first: bool = False) -> list:
    env = {k: v for k, v in os.environ.items() if k != _units.UNIT_CACHE_VARIABLE}
    if cache is not None:
        env[_units.UNIT_CACHE_VARIABLE] = cache
    code = ("import pint; pint.get_application_registry().Quantity(1, 's')\n"
            if pint_first else "") + REGISTRY_FROM_CACHE
    done = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                          text=True, check=True)
    return json.loads(done.stdout)


@pytest.mark.integration
def test_the_registry_is_built_from_a_warmed_private_cache_and_reads_the_same(tmp_path):
    cache = tmp_path / "units"
    cache.mkdir(mode=0o700)

    def written():
        return {p.name: p.stat().st_mtime_ns for p in cache.iterdir()}

    assert registry_in_a_fresh_python(str(cache))[0] == "None"   # not filled: not used
    assert written() == {}                                       # nor written
    assert _units.warm_unit_cache(cache)
    warmed = written()
    assert any(name.endswith(".pickle") for name in warmed)
    folder, rpm, _ = registry_in_a_fresh_python(str(cache))
    assert folder == str(cache)
    assert rpm == pytest.approx(600 * 2 * math.pi / 60, rel=1e-12)   # 62.83 rad/s by hand
    assert written() == warmed                          # read, nothing written again
    assert _units.warm_unit_cache(cache)                # warm already: left as it is
    assert written() == warmed
    assert registry_in_a_fresh_python(None)[:2] == ["None", rpm]


@pytest.mark.integration
def test_a_registry_already_in_use_is_left_as_it_was(tmp_path):
    # a student's quantities made before the first check stay compatible with the check's
    cache = tmp_path / "units"
    cache.mkdir(mode=0o700)
    _units.warm_unit_cache(cache)
    warmed = sorted(cache.iterdir())
    assert registry_in_a_fresh_python(str(cache), pint_first=True)[0] == "None"
    assert sorted(cache.iterdir()) == warmed


def test_a_cache_that_cannot_be_filled_is_not_used_and_stops_nothing(tmp_path):
    cache = tmp_path / "units"
    cache.mkdir(mode=0o700)
    assert _units.warm_unit_cache(cache, python=str(tmp_path / "no-python")) is False
    assert list(cache.iterdir()) == []


def test_a_unit_cache_others_can_write_is_refused(tmp_path, monkeypatch):
    cache = tmp_path / "units"
    cache.mkdir(mode=0o700)
    cache.chmod(0o770)
    monkeypatch.setenv(_units.UNIT_CACHE_VARIABLE, str(cache))
    with pytest.raises(ValueError, match="CTRLMODELS_UNIT_CACHE=.* no one else can write"):
        private_folder(_units.UNIT_CACHE_VARIABLE)
