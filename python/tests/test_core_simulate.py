"""gyronoise.simulate: the bits and the truth `gyronoise simulate` writes, from a path,
YAML text or a dict; the reader's errors as InputError."""
from __future__ import annotations

import json

import numpy as np
import pytest

import gyronoise
from core_support import SCENARIOS, cli

PAPER = SCENARIOS / "pid_davar_paper_static.yaml"


def cli_run(tmp_path, scenario, *options):
    out = tmp_path / "run"
    cli("simulate", scenario, "--format", "f64", "--out", out, *options)
    truth = json.loads((out / "truth.json").read_text())
    files = {f["axis"]: out / f["path"] for f in truth.pop("record")["files"]}
    return {axis: np.fromfile(path, dtype="<f8") for axis, path in files.items()}, truth


@pytest.mark.parametrize("scenario, options", [
    (PAPER, {"seed": 12345}),
    (PAPER, {"seed": 7, "duration": 100.0}),
    (SCENARIOS / "three_axis.yaml", {"seed": 9}),
])
def test_samples_and_truth_are_the_cli_s_bit_for_bit(tmp_path, scenario, options):
    cli_options = [f"--seed={options['seed']}"] + ([f"--duration={options['duration']}"] if "duration" in options else [])
    samples, truth = cli_run(tmp_path, scenario, *cli_options)
    run = gyronoise.simulate(scenario, **options)
    assert list(run.samples) == list(samples)
    for axis, values in samples.items():
        assert run.samples[axis].dtype == np.float64
        assert run.samples[axis].tobytes() == values.tobytes(), axis
    assert run.truth == truth
    assert run.rate == truth["sample_rate_hz"] and run.unit == "rad/s"


def test_path_text_and_dict_are_one_scenario():
    import yaml  # Debian's python3-yaml, only to turn the shipped file into a dict here

    text = PAPER.read_text()
    from_path = gyronoise.simulate(str(PAPER))
    from_text = gyronoise.simulate(text)
    from_dict = gyronoise.simulate(yaml.safe_load(text))
    for other in (from_text, from_dict):
        assert other.samples["x"].tobytes() == from_path.samples["x"].tobytes()
        assert other.truth == from_path.truth
    assert from_path.truth["seed"] == 20230792  # the scenario's own seed by default


def test_threads_units_and_seeds():
    one = gyronoise.simulate(PAPER, seed=3, duration=60.0)
    two = gyronoise.simulate(PAPER, seed=3, duration=60.0, threads=2)
    assert one.samples["x"].tobytes() == two.samples["x"].tobytes()
    assert len(one.samples["x"]) == 6000
    in_deg_s = gyronoise.simulate(PAPER, seed=3, duration=60.0, units="deg/s")
    np.testing.assert_allclose(in_deg_s.samples["x"] * np.pi / 180, one.samples["x"], rtol=1e-15)
    assert in_deg_s.unit == "deg/s"
    other = gyronoise.simulate(PAPER, seed=4, duration=60.0)
    assert not np.array_equal(other.samples["x"], one.samples["x"])
    assert gyronoise.simulate(PAPER, seed=2**64 - 1, duration=1.0).truth["seed"] == 2**64 - 1


@pytest.mark.parametrize("scenario, key, where", [
    ("seed: 1\nsample_rate_hz: 100\nduration_s: 10\naxes:\n  - name: x\n    noise: {N: 1 furlong}\n",
     "axes[0].noise.N", "scenario_text:6"),
    ({"seed": 1, "sample_rate_hz": 100, "duration_s": -1, "axes": [{"name": "x", "noise": {"N": "1 deg/sqrt(h)"}}]},
     "duration_s", "scenario_dict:4"),
    ({"seed": 1, "sample_rate_hz": 100, "duration_s": 10}, "axes", "scenario_dict:1"),
    ({"seed": 1, "sample_rate_hz": 100, "duration_s": 10, "colour": "red"}, "colour", "scenario_dict"),
])
def test_scenario_errors_name_the_key_and_the_line(scenario, key, where):
    with pytest.raises(gyronoise.InputError) as error:
        gyronoise.simulate(scenario)
    assert error.value.key == key
    assert str(error.value).startswith(where)


@pytest.mark.parametrize("argument, value", [("seed", -1), ("seed", 2**64), ("seed", 1.5), ("duration", 0.0),
                                              ("units", "rad"), ("threads", 0)])
def test_bad_overrides_are_input_errors(argument, value):
    with pytest.raises(gyronoise.InputError):
        gyronoise.simulate(PAPER, **{argument: value})


def test_a_missing_file_is_named():
    with pytest.raises(gyronoise.InputError, match="no_such.yaml"):
        gyronoise.simulate("no_such.yaml")
    with pytest.raises(gyronoise.InputError):
        gyronoise.simulate(42)
