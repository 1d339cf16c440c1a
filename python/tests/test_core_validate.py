"""gyronoise.validate: the CLI's results.json, for any thread count; the progress callback."""
from __future__ import annotations

import json
import subprocess

import pytest

import gyronoise
from core_support import EXECUTABLE, SCENARIOS, cli

PAPER = str(SCENARIOS / "pid_davar_paper_static.yaml")
STUDY = {"trials": 6, "methods": "ceres,slopes", "duration": 300.0, "seed": 11}


def test_a_study_is_the_cli_s_results_json(tmp_path):
    cli("validate", PAPER, "--trials", "6", "--methods", "ceres,slopes", "--duration", "300", "--seed", "11",
        "--no-progress", "--out", tmp_path)
    expected = json.loads((tmp_path / "results.json").read_text())
    results = gyronoise.validate(PAPER, **STUDY)
    assert results == expected


def test_a_scenario_with_bursts_runs_the_dynamic_study_as_the_cli(tmp_path):
    weak_burst = str(SCENARIOS / "weak_burst.yaml")
    cli("validate", weak_burst, "--trials", "2", "--methods", "pelt,davar:1001", "--no-tracks", "--no-html",
        "--no-progress", "--out", tmp_path)
    expected = json.loads((tmp_path / "results.json").read_text())
    calls = []
    results = gyronoise.validate(weak_burst, trials=2, methods=("pelt", "davar:1001"), tracks=False,
                                 progress=lambda done, total: calls.append(done))
    assert results == expected
    assert calls == [1, 2]
    with pytest.raises(gyronoise.InputError) as error:
        gyronoise.validate(weak_burst, trials=2, methods="ceres")  # fit methods score stationary scenarios
    assert error.value.key == "methods"


def test_threads_do_not_change_the_study_and_progress_counts_every_trial():
    calls = []
    one = gyronoise.validate(PAPER, **STUDY, progress=lambda done, total: calls.append((done, total)))
    assert calls == [(d, 6) for d in range(1, 7)]
    two = gyronoise.validate(PAPER, **STUDY, threads=2)
    assert one == two


def test_an_exception_in_progress_stops_the_study_and_is_raised():
    calls = []

    def progress(done, total):
        calls.append(done)
        if done == 2:
            raise KeyboardInterrupt("stop")

    with pytest.raises(KeyboardInterrupt, match="stop"):
        gyronoise.validate(PAPER, trials=50, methods="slopes", duration=60.0, progress=progress)
    assert calls == [1, 2]


def test_the_scores_are_those_of_the_methods_asked_for():
    results = gyronoise.validate(PAPER, trials=3, methods=["slopes", "paper"], duration=120.0, keep_trials=False)
    assert [m["method"] for m in results["methods"]] == ["slopes", "paper"]
    assert "trials" not in results or not results["trials"]


@pytest.mark.parametrize("kwargs, key", [
    ({"trials": 0}, "trials"),
    ({"threads": 300}, "threads"),
    ({"methods": "magic"}, "methods"),
    ({"terms": "X"}, "terms"),
    ({"taus": "log:200"}, "taus"),
    ({"estimator": "mdev"}, "estimator"),
    ({"confidence": 1e-7}, "confidence"),  # the CLI's --confidence range (analysis/edf.hpp)
    ({"reweight": 0}, "reweight"),
    ({"misfit_p": 1.0}, "misfit_p"),
    ({"selection_z": 0.0}, "selection_z"),
    ({"ramp_model": "linear"}, "ramp_model"),
    ({"tau_correlation": "none"}, "tau_correlation"),
    ({"seed": -3}, "seed"),
    ({"progress": 5}, "progress"),
])
def test_bad_study_options(kwargs, key):
    with pytest.raises(gyronoise.InputError) as error:
        gyronoise.validate(PAPER, **{"trials": 2, "duration": 60.0, **kwargs})
    if key:
        assert error.value.key == key


def test_every_static_argument_maps_as_the_cli_s_option(tmp_path):
    # One mapping (validation::validation_options) serves both front ends: with every
    # static argument away from its default the results.json (its "options" included) is
    # the CLI's, a listed tau grid included.
    cli("validate", PAPER, "--trials", "2", "--methods", "ceres,slopes", "--duration", "120", "--seed", "5",
        "--estimator", "adev", "--taus", "0.5,2,8", "--terms", "truth", "--confidence", "0.9", "--reweight", "3",
        "--selection-z", "2", "--misfit-p", "0.05", "--ramp-model", "deterministic", "--tau-correlation", "ignored",
        "--no-progress", "--out", tmp_path)
    expected = json.loads((tmp_path / "results.json").read_text())
    results = gyronoise.validate(PAPER, trials=2, methods=["ceres", "slopes"], duration=120.0, seed=5,
                                 estimator="adev", taus=[0.5, 2.0, 8.0], terms="truth", confidence=0.9, reweight=3,
                                 selection_z=2.0, misfit_p=0.05, ramp_model="deterministic",
                                 tau_correlation="ignored")
    assert results == expected
    assert results["options"]["ramp_model"] == "deterministic"


@pytest.mark.parametrize("kwargs, option, value", [
    ({"ramp_model": "linear"}, "--ramp-model", "linear"),
    ({"taus": "log:200"}, "--taus", "log:200"),
    ({"confidence": 1e-7}, "--confidence", "1e-07"),
])
def test_a_bad_argument_is_named_as_each_front_end_names_it(kwargs, option, value):
    if not EXECUTABLE.exists():
        pytest.skip(f"the gyronoise CLI is not built ({EXECUTABLE})")
    (key, given), = kwargs.items()
    done = subprocess.run([str(EXECUTABLE), "validate", PAPER, "--trials", "2", option, str(given), "--no-progress"],
                          capture_output=True, text=True)
    assert done.returncode == 2 and option in done.stderr and value in done.stderr, done.stderr
    with pytest.raises(gyronoise.InputError) as error:
        gyronoise.validate(PAPER, trials=2, duration=60.0, **kwargs)
    assert error.value.key == key
    assert value in str(error.value)
