"""gyronoise.davar: the CLI's fixed-window surface number for number; gyronoise.changes:
a variance step found where it is, within its interval."""
from __future__ import annotations

import numpy as np
import pytest

import gyronoise
from core_support import cli_json


@pytest.mark.parametrize("options, cli_options", [
    ({"window": 1001, "step": 50}, ["--window", "1001", "--step", "50"]),
    ({"window": "12.5s", "step": "0.3s", "placement": "shifted", "estimator": "ohdev", "taus": "decade",
      "output_units": "deg/h", "noise_id": 0},
     ["--window", "12.5s", "--step", "0.3s", "--placement", "shifted", "-e", "ohdev", "--taus", "decade",
      "--output-units", "deg/h", "--noise-id", "0"]),
    ({"window": 501}, ["--window", "501", "--step", "auto"]),
])
def test_the_surface_is_the_cli_s(tmp_path, options, cli_options):
    y = np.random.default_rng(5).normal(0.0, 0.02, 30_000)
    record = tmp_path / "record.f64"
    y.astype("<f8").tofile(record)
    expected = cli_json("davar", record, "--rate", "100", "--tracks", "none", "--output", "json", *cli_options)
    surface = gyronoise.davar(y, rate=100.0, **options)
    assert surface.unit == expected["deviation_unit"] and surface.estimator == expected["estimator"]
    assert surface.step_samples == expected["window"]["step_samples"]
    np.testing.assert_array_equal(surface.window_t_s, expected["windows"]["t_s"])
    for field in ("t_s", "tau_s", "m", "n", "deviation", "ci_low", "ci_high", "edf", "alpha"):
        np.testing.assert_array_equal(getattr(surface, field), expected["surface"][field], err_msg=field)
    grid = surface.grid()
    assert grid.shape == (len(surface.window_t_s), len(np.unique(surface.tau_s)))


def test_a_davar_window_is_the_allan_curve_of_its_stretch():
    # The fast engine is exact: window k's points equal allan() of its phase stretch to
    # rounding (docs/davar.md; 1e-9 relative covers the double-double prefix sums).
    y = np.random.default_rng(6).normal(size=10_000)
    surface = gyronoise.davar(y, rate=10.0, window=2001, step=997)
    for k, start in enumerate(surface.window_start):
        stretch = y[start:start + surface.window_samples[k]]
        curve = gyronoise.allan(stretch, rate=10.0)["oadev"]
        np.testing.assert_allclose(surface.grid()[k][:len(curve)], curve.deviation[:surface.grid().shape[1]],
                                   rtol=1e-9)


@pytest.mark.parametrize("kwargs, key", [
    ({"window": 1000}, "window"), ({"window": 3}, "window"), ({"window": "0s"}, "window"),
    ({"window": "ten"}, "window"), ({"window": 50_001}, "window"), ({"step": 0}, "step"),
    ({"step": "0.001s"}, "step"), ({"estimator": "mdev"}, "estimator"), ({"placement": "middle"}, None),
])
def test_bad_davar_arguments(kwargs, key):
    with pytest.raises(gyronoise.InputError) as error:
        gyronoise.davar(np.random.default_rng(7).normal(size=50_000), rate=100.0, **kwargs)
    if key:
        assert error.value.key == key


def test_a_variance_step_is_found_inside_its_interval():
    # sigma 1 -> 3 -> 1 at 500 s and 800 s (100 Hz): a contrast of 9 over 3e4 samples is far
    # above MBIC's penalty; the edges' 95 % intervals contain the true times on this seed,
    # and the contrasts are 9 and 1/9 within 10 % (their sampling error is ~1 %).
    rng = np.random.default_rng(8)
    y = np.concatenate([rng.normal(0, 1, 50_000), rng.normal(0, 3, 30_000), rng.normal(0, 1, 40_000)])
    found = gyronoise.changes(y, rate=100.0)
    assert list(found.direction) == ["onset", "rest"]
    for truth, low, high in zip((500.0, 800.0), found.ci_low_s, found.ci_high_s):
        assert low <= truth <= high
    np.testing.assert_allclose(found.contrast, [9.0, 1 / 9.0], rtol=0.1)
    assert len(gyronoise.changes(rng.normal(size=50_000), rate=100.0)) == 0
    shifted = gyronoise.changes(y, rate=100.0, t0=10.0, method="binseg", max_changes=1)
    assert len(shifted) == 1


@pytest.mark.parametrize("kwargs, key", [
    ({"method": "cusum"}, "method"), ({"cost": "mean"}, "cost"), ({"penalty": "aic"}, "penalty"),
    ({"penalty": -1.0}, None), ({"confidence": 2.0}, None), ({"t0": float("inf")}, "t0"),
])
def test_bad_changes_arguments(kwargs, key):
    with pytest.raises(gyronoise.InputError) as error:
        gyronoise.changes(np.random.default_rng(9).normal(size=1000), rate=10.0, **kwargs)
    if key:
        assert error.value.key == key
