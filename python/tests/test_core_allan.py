"""gyronoise.allan: the CLI's numbers, the published NBS14 values, every option."""
from __future__ import annotations

import numpy as np
import pytest

import gyronoise
from core_support import REFERENCE, cli_json

ESTIMATORS = ("adev", "oadev", "mdev", "tdev", "hdev", "ohdev", "totdev")


def white_rate(n: int, seed: int = 7, sigma: float = 0.01) -> np.ndarray:
    return np.random.default_rng(seed).normal(0.002, sigma, n)


def nbs14_published() -> dict[str, tuple[float, float]]:
    table = {}
    for line in (REFERENCE / "nbs14" / "nbs14_10_deviations.txt").read_text().splitlines():
        if line.strip() and not line.startswith("#"):
            name, at1, at2 = line.split()
            table[name] = (float(at1), float(at2))
    return table


def test_nbs14_matches_the_published_deviations_to_their_seven_digits():
    # NIST SP 1065's NBS14 values are printed with 7 significant digits: half a unit of
    # the last one is <= 5.5e-7 relative for these magnitudes.
    phase = np.loadtxt(REFERENCE / "nbs14" / "nbs14_10_phase.txt")
    curves = gyronoise.allan(phase, rate=1.0, input_kind="angle", units="s", estimators=ESTIMATORS, taus=[1.0, 2.0])
    for name, (at1, at2) in nbs14_published().items():
        np.testing.assert_allclose(curves[name].tau_s, [1.0, 2.0])
        np.testing.assert_allclose(curves[name].deviation, [at1, at2], rtol=6e-7, err_msg=name)
    assert curves["oadev"].unit == "1" and curves["tdev"].unit == "s"


@pytest.mark.parametrize("options, cli_options", [
    ({}, []),
    ({"estimators": ESTIMATORS, "taus": "decade"}, ["-e", ",".join(ESTIMATORS), "--taus", "decade"]),
    ({"estimators": ("oadev", "tdev"), "taus": "log:7", "confidence": 0.9, "noise_id": "stable32",
      "edf_model": "stable32", "units": "deg/s", "output_units": "deg/h"},
     ["-e", "oadev,tdev", "--taus", "log:7", "--confidence", "0.9", "--noise-id", "stable32", "--edf-model",
      "stable32", "--units", "deg/s", "--output-units", "deg/h"]),
    ({"estimators": "mdev,ohdev", "taus": [0.01, 0.05, 2.5], "noise_id": -1},
     ["-e", "mdev,ohdev", "--taus", "0.01,0.05,2.5", "--noise-id", "-1"]),
    ({"input_kind": "angle", "units": "rad", "estimators": ("adev", "tdev"), "taus": "all"},
     ["--input-kind", "angle", "--units", "rad", "-e", "adev,tdev", "--taus", "all"]),
])
def test_every_number_is_the_cli_s(tmp_path, options, cli_options):
    # The CLI's JSON holds the shortest round-trip text of each double: equality is exact.
    y = white_rate(20_000)
    if options.get("input_kind") == "angle":
        y = np.cumsum(y) * 0.01
    record = tmp_path / "record.f64"
    y.astype("<f8").tofile(record)
    expected = cli_json("allan", record, "--rate", "100", "--output", "json", *cli_options)
    curves = gyronoise.allan(y, rate=100.0, **options)
    assert list(curves) == list(expected["estimators"])
    for name, entry in expected["estimators"].items():
        curve = curves[name]
        assert curve.unit == entry["unit"] and curve.estimator == name
        for field, column in [("tau_s", "tau_s"), ("m", "m"), ("n", "n"), ("deviation", "deviation"),
                              ("ci_low", "ci_low"), ("ci_high", "ci_high"), ("edf", "edf"), ("alpha", "alpha")]:
            np.testing.assert_array_equal(getattr(curve, field), [p[column] for p in entry["points"]],
                                          err_msg=f"{name}.{field}")


def test_grids_and_the_refusal_past_the_largest_defined_factor():
    y = white_rate(1000)
    octave = gyronoise.allan(y)["oadev"]
    np.testing.assert_array_equal(octave.m, [1, 2, 4, 8, 16, 32, 64, 128])  # m <= (1001 - 2) / 4
    listed = gyronoise.allan(y, taus=np.array([1.0, 500.0]))["oadev"]  # oadev is defined up to m = 500
    np.testing.assert_array_equal(listed.m, [1, 500])
    with pytest.raises(gyronoise.InputError, match="too few samples for tau = 501 s") as error:
        gyronoise.allan(y, taus=[501.0])
    assert error.value.key == "taus" and error.value.value == "501"
    with pytest.raises(gyronoise.InputError) as error:
        gyronoise.allan(y, taus="log:0")
    assert error.value.key == "taus"


def test_angle_samples_give_the_rate_record_s_curve():
    # Every estimator is invariant to the mean rate that phase_from_rate and
    # phase_from_angle remove in different ways: equal to rounding (1e-9 relative).
    tau0 = 0.01
    y = white_rate(50_000)
    angle = np.concatenate([[0.0], np.cumsum(y) * tau0])
    for name in ESTIMATORS:
        from_rate = gyronoise.allan(y, rate=1 / tau0, estimators=name)[name]
        from_angle = gyronoise.allan(angle, rate=1 / tau0, input_kind="angle", estimators=name)[name]
        np.testing.assert_array_equal(from_rate.m, from_angle.m)
        np.testing.assert_allclose(from_rate.deviation, from_angle.deviation, rtol=1e-9, err_msg=name)


def test_white_noise_oadev_at_tau0_is_its_sigma_within_its_interval():
    # OADEV of white rate noise at m = 1 estimates sigma; with N = 2e5 samples its
    # relative standard error is about 1 / sqrt(2 * edf) ~ 0.2 %: 1 % is 5 standard errors.
    sigma = 0.01
    curve = gyronoise.allan(white_rate(200_000, sigma=sigma), rate=100.0, confidence=0.9999)["oadev"]
    assert abs(curve.deviation[0] / sigma - 1) < 0.01
    assert curve.ci_low[0] < sigma < curve.ci_high[0]
    assert curve.alpha[0] == 0  # white FM identified


def test_units_and_output_units_scale_by_the_unit_table():
    y = white_rate(10_000)
    rad = gyronoise.allan(y, rate=100.0, estimators=("oadev", "tdev"))
    in_deg_h = gyronoise.allan(y, rate=100.0, estimators=("oadev", "tdev"), output_units="deg/h")
    deg_h = np.pi / 180 / 3600
    np.testing.assert_allclose(in_deg_h["oadev"].deviation * deg_h, rad["oadev"].deviation, rtol=1e-14)
    np.testing.assert_allclose(in_deg_h["tdev"].deviation * np.pi / 180, rad["tdev"].deviation, rtol=1e-14)
    assert (rad["oadev"].unit, rad["tdev"].unit) == ("rad/s", "rad")
    assert (in_deg_h["oadev"].unit, in_deg_h["tdev"].unit) == ("deg/h", "deg")
    with pytest.raises(gyronoise.InputError) as error:
        gyronoise.allan(y, output_units="rad")
    assert error.value.key == "output_units"
    with pytest.raises(gyronoise.InputError) as error:
        gyronoise.allan(y, units="deg")  # an angle unit for rate samples
    assert error.value.key == "units" and error.value.value == "deg"


def test_threads_give_bit_identical_curves():
    y = white_rate(300_000)
    one = gyronoise.allan(y, estimators=ESTIMATORS, threads=1)
    two = gyronoise.allan(y, estimators=ESTIMATORS, threads=2)
    for name in ESTIMATORS:
        np.testing.assert_array_equal(one[name].deviation, two[name].deviation)
        np.testing.assert_array_equal(one[name].ci_high, two[name].ci_high)


@pytest.mark.parametrize("argument, value", [
    ("rate", 0.0), ("rate", float("nan")), ("rate", 2e9), ("input_kind", "phase"), ("estimators", "allan"),
    ("confidence", 1.0), ("noise_id", "3"), ("noise_id", 5),
    ("edf_model", "exact"), ("threads", 0), ("units", "furlong/s"),
])
def test_each_bad_option_names_itself(argument, value):
    with pytest.raises(gyronoise.InputError) as error:
        gyronoise.allan(white_rate(100), **{argument: value})
    assert isinstance(error.value, ValueError)
    assert str(error.value)


def test_records_too_short_are_refused_in_the_record_s_terms():
    with pytest.raises(gyronoise.InputError, match="oadev needs at least 5 rate samples"):
        gyronoise.allan(white_rate(4))


@pytest.mark.parametrize("kwargs", [
    {},
    {"input_kind": "angle", "units": "s", "taus": "all"},
    {"units": "mrad/s", "taus": [0.01, 0.3, 1.0]},
    {"units": "1", "taus": "log:5", "threads": 2},
])
def test_deviations_are_allan_s_without_the_intervals(kwargs):
    y = white_rate(30_000)
    full = gyronoise.allan(y, rate=100.0, estimators=ESTIMATORS, **kwargs)
    for name in ESTIMATORS:
        fast = gyronoise.deviations(y, rate=100.0, estimator=name, **kwargs)
        assert (fast.estimator, fast.unit) == (name, full[name].unit)
        for field in ("tau_s", "m", "n", "deviation"):
            np.testing.assert_array_equal(getattr(fast, field), getattr(full[name], field), err_msg=f"{name}.{field}")


def test_deviations_refuse_what_allan_refuses():
    for kwargs, key in [({"estimator": "oadev,mdev"}, "estimator"), ({"taus": [1e6]}, "taus"), ({"threads": 0}, "threads")]:
        with pytest.raises(gyronoise.InputError) as error:
            gyronoise.deviations(white_rate(1000), **kwargs)
        assert error.value.key == key
