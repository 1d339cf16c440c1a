"""gyronoise.fit: the CLI's fit of a record and of a curve, every method, the truth inside
the interval on a fixed seed, and the refusals."""
from __future__ import annotations

import numpy as np
import pytest

import gyronoise
from core_support import SCENARIOS, cli_json

PAPER = SCENARIOS / "pid_davar_paper_static.yaml"
METHODS = ("ceres", "nlopt", "slopes", "paper", "unweighted")


@pytest.fixture(scope="module")
def paper_record(tmp_path_factory):
    run = gyronoise.simulate(PAPER, seed=20230792)
    path = tmp_path_factory.mktemp("fit") / "paper.f64"
    run.samples["x"].astype("<f8").tofile(path)
    return run, path


def without_source(report: dict) -> dict:
    return {k: v for k, v in report.items() if k != "source"}


@pytest.mark.parametrize("method", METHODS)
def test_a_record_s_fit_is_the_cli_s(paper_record, method):
    run, path = paper_record
    expected = cli_json("fit", path, "--rate", "100", "--method", method, "--output", "json")
    result = gyronoise.fit(run.samples["x"], run.rate, method=method)
    assert without_source(result.report) == without_source(expected)
    assert result.method == method


def test_options_reach_the_fit_as_on_the_command_line(paper_record):
    run, path = paper_record
    expected = cli_json("fit", path, "--rate", "100", "--terms", "N,B,K", "--confidence", "0.9", "--taus", "log:10",
                        "--selection-z", "2", "--ramp-model", "deterministic", "--tau-correlation", "ignored",
                        "--noise-id", "0", "--units", "deg/s", "--output", "json")
    result = gyronoise.fit(run.samples["x"], 100.0, terms=("N", "B", "K"), confidence=0.9, taus="log:10",
                           selection_z=2.0, ramp_model="deterministic", tau_correlation="ignored", noise_id=0,
                           units="deg/s")
    assert without_source(result.report) == without_source(expected)


def test_a_curve_s_fit_is_the_cli_s_fit_of_the_curve_file(paper_record, tmp_path):
    run, path = paper_record
    curve_file = tmp_path / "curve.csv"
    cli_json  # the CLI writes the curve; its numbers are shortest round-trip text
    from core_support import cli
    cli("allan", path, "--rate", "100", "--output", "csv", "--output-units", "deg/h", "-o", curve_file)
    expected = cli_json("fit", curve_file, "--tau0", "0.01", "--output", "json")
    curve = gyronoise.allan(run.samples["x"], run.rate, output_units="deg/h")["oadev"]
    from_result = gyronoise.fit(curve)
    from_arrays = gyronoise.fit(tau=curve.tau_s, deviation=curve.deviation, n=curve.n, edf=curve.edf, m=curve.m,
                                units="deg/h", tau0=0.01)
    for result in (from_result, from_arrays):
        assert without_source(result.report) == without_source(expected)


def test_the_truth_lies_in_each_interval_on_this_seed(paper_record):
    # The 95 % intervals cover N at their nominal rate (docs/validation.md); on this fixed
    # seed N = 1.72 deg/sqrt(h) is inside, and the estimate within 2 % (its interval's
    # half-width is about 0.6 %).
    run, _ = paper_record
    truth_n = run.truth["axes"][0]["segments"][0]["N_deg_per_sqrt_h"]
    n = gyronoise.fit(run.samples["x"], run.rate)["N"]
    assert n.fitted and n.unit == "deg/sqrt(h)" and n.si_unit == "rad/sqrt(s)"
    assert n.ci_low < truth_n < n.ci_high
    assert abs(n.value / truth_n - 1) < 0.02
    assert n.si_value == pytest.approx(n.value * np.pi / 180 / 60, rel=1e-12)


def test_curve_arrays_without_record_length_are_refused_naming_it():
    tau = np.array([0.01, 0.02, 0.04, 0.08, 0.16])
    with pytest.raises(gyronoise.InputError):
        gyronoise.fit(tau=tau, deviation=1e-3 / np.sqrt(tau), units="rad/s")  # no n, edf or duration
    result = gyronoise.fit(tau=tau, deviation=1e-3 / np.sqrt(tau), units="rad/s", duration=100.0)
    # Noise-free white-noise curve: N = 1e-3 rad/sqrt(s) up to the fit's log-chi-square bias term
    # (digamma(nu/2) - ln(nu/2), of order 1/nu at these EDFs): within 0.1 %.
    assert result["N"].fitted and result["N"].si_value == pytest.approx(1e-3, rel=1e-3)


@pytest.mark.parametrize("kwargs, key", [
    ({"method": "magic"}, "method"),
    ({"terms": "N,N"}, "terms"),
    ({"terms": "truth"}, "terms"),
    ({"estimator": "mdev"}, None),
    ({"taus": "log:500"}, "taus"),
    ({"confidence": 0.0}, None),
])
def test_bad_fit_options(paper_record, kwargs, key):
    run, _ = paper_record
    with pytest.raises(gyronoise.InputError) as error:
        gyronoise.fit(run.samples["x"][:20000], run.rate, **kwargs)
    if key:
        assert error.value.key == key


def test_a_curve_and_a_record_at_once_is_refused():
    with pytest.raises(gyronoise.InputError) as error:
        gyronoise.fit(np.ones(10), tau=[1.0], deviation=[1.0])
    assert error.value.key == "data"
    with pytest.raises(gyronoise.InputError) as error:
        gyronoise.fit()
    assert error.value.key == "data"
    with pytest.raises(gyronoise.InputError) as error:
        gyronoise.fit(tau=[1.0, 2.0], deviation=[1.0])
    assert error.value.key == "deviation"


def test_kalibr_yaml_is_the_cli_s_file(paper_record, tmp_path):
    # 600 s do not resolve K (z < 2): refused unless the upper bound is allowed, as --kalibr.
    run, path = paper_record
    from core_support import cli
    kalibr = tmp_path / "imu.yaml"
    cli("fit", path, "--rate", "100", "--kalibr", kalibr, "--kalibr-allow-unresolved", "-o", tmp_path / "fit.txt")
    result = gyronoise.fit(run.samples["x"], run.rate)
    # The header names the source: the file for the CLI, "array" for the module.
    assert result.kalibr_yaml(allow_unresolved=True) == kalibr.read_text().replace(str(path), "array")
    with pytest.raises(gyronoise.InputError, match="K") as error:
        result.kalibr_yaml()
    assert error.value.key == "kalibr"
