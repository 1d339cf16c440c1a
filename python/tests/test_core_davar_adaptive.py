"""gyronoise.davar's adaptive window (PID-DAVAR), its window trace and its coefficient
tracks: the CLI's `gyronoise davar --output json` for the same record, number for number.

The CLI's JSON writes every double to its shortest round-trip text (nlohmann-json), so
exact equality of the arrays is equality to the last printed digit, and equally of the
CSV files (written from the same doubles, with fewer digits)."""
from __future__ import annotations

import numpy as np
import pytest

import gyronoise
from core_support import cli_json


def _burst_record(seed: int) -> np.ndarray:
    # 100 Hz: 200 s quiet, 50 s with three times the noise, 200 s quiet: the law must
    # shorten the window in the burst (the trace is not constant) for the test to bite.
    rng = np.random.default_rng(seed)
    return np.concatenate([rng.normal(0, 0.02, 20_000), rng.normal(0, 0.06, 5_000), rng.normal(0, 0.02, 20_000)])


def _cli(tmp_path, y, *options):
    record = tmp_path / "record.f64"
    y.astype("<f8").tofile(record)
    return cli_json("davar", record, "--rate", "100", "--output", "json", *options)


def _assert_trace_and_surface(result, expected):
    assert result.unit == expected["deviation_unit"] and result.estimator == expected["estimator"]
    assert result.step_samples == expected["window"]["step_samples"]
    assert result.window_rule == expected["window"]["rule"]
    assert result.index_name == expected["index"]
    np.testing.assert_array_equal(result.window_t_s, expected["windows"]["t_s"])
    np.testing.assert_array_equal(result.window_samples, expected["windows"]["window_samples"])
    np.testing.assert_array_equal(result.index, expected["windows"]["index"])
    for field in ("t_s", "tau_s", "m", "n", "deviation", "ci_low", "ci_high", "edf", "alpha"):
        np.testing.assert_array_equal(getattr(result, field), expected["surface"][field], err_msg=field)


def _masked(values):
    """A JSON column with nulls as the masked array the module returns."""
    mask = np.array([v is None for v in values])
    return np.ma.MaskedArray([0.0 if v is None else v for v in values], mask=mask)


def _assert_tracks(tracks, expected):
    assert tracks is not None and "tracks" in expected
    e = expected["tracks"]
    assert tracks.confidence == e["confidence"]
    assert tracks.terms == list(e["terms"])
    np.testing.assert_array_equal(tracks.fit_ok, e["fit_ok"])
    expected_chi2 = _masked(e["chi2_per_dof"])
    np.testing.assert_array_equal(tracks.chi2_per_dof.mask, expected_chi2.mask)
    np.testing.assert_array_equal(tracks.chi2_per_dof.compressed(), expected_chi2.compressed())
    np.testing.assert_array_equal(tracks.t_s, expected["windows"]["t_s"])
    np.testing.assert_array_equal(tracks.window_s, np.asarray(expected["windows"]["window_samples"]) * 0.01)
    for name, column in e["terms"].items():
        track = tracks[name]
        assert track.unit == column["unit"]
        for field in ("value", "ci_low", "ci_high"):
            want = _masked(column[field])
            got = getattr(track, field)
            np.testing.assert_array_equal(got.mask, want.mask, err_msg=f"{name} {field} mask")
            np.testing.assert_array_equal(got.compressed(), want.compressed(), err_msg=f"{name} {field}")
            assert np.all(np.isfinite(got.data))
        np.testing.assert_array_equal(track.resolved, [bool(r) for r in column["resolved"]], err_msg=f"{name} resolved")


def test_the_default_is_the_cli_s_adaptive_window_with_n_b_k_tracks(tmp_path):
    y = _burst_record(21)
    expected = _cli(tmp_path, y)
    result = gyronoise.davar(y, rate=100.0)
    assert result.window_rule.startswith("adaptive (PID-DAVAR")
    # The law moved the window: shortest in the burst, longest in the quiet stretches.
    assert result.window_samples.min() < result.window_samples.max()
    _assert_trace_and_surface(result, expected)
    _assert_tracks(result.tracks, expected)
    assert result.tracks.terms == ["N", "B", "K"]
    with pytest.raises(ValueError):
        result.grid()  # windows of different lengths have different tau grids


@pytest.mark.parametrize("options, cli_options", [
    ({"index": "kurtosis", "pid": (20.0, 400.0, 0.0), "set_point": 0.3, "window_bounds": ("6s", "25s"),
      "initial_window": 2001, "step": 20, "placement": "shifted", "tracks": "auto", "track_confidence": 0.9,
      "output_units": "deg/h", "threads": 2},
     ["--index", "kurtosis", "--pid", "20,400,0", "--set-point", "0.3", "--window-bounds", "6s,25s",
      "--initial-window", "2001", "--step", "20", "--placement", "shifted", "--tracks", "auto",
      "--track-confidence", "0.9", "--output-units", "deg/h", "--threads", "2"]),
    ({"index": "paper", "pid": "5,100,1", "window_bounds": "801,2401", "step": "0.25s", "tracks": "N,K",
      "taus": "decade"},
     ["--index", "paper", "--pid", "5,100,1", "--window-bounds", "801,2401", "--step", "0.25s",
      "--tracks", "N,K", "--taus", "decade"]),
])
def test_adaptive_options_are_the_cli_s(tmp_path, options, cli_options):
    y = _burst_record(22)
    expected = _cli(tmp_path, y, *cli_options)
    result = gyronoise.davar(y, rate=100.0, **options)
    _assert_trace_and_surface(result, expected)
    _assert_tracks(result.tracks, expected)


def test_fixed_windows_have_the_cli_s_index_and_tracks(tmp_path):
    y = _burst_record(23)
    expected = _cli(tmp_path, y, "--window", "1501", "--step", "100", "--index", "kurtosis", "--tracks", "N,B")
    result = gyronoise.davar(y, rate=100.0, window=1501, step=100, index="kurtosis", tracks="N,B")
    _assert_trace_and_surface(result, expected)
    _assert_tracks(result.tracks, expected)
    assert result.grid().shape[0] == len(result.window_t_s)


def test_ohdev_has_no_tracks_unless_asked_and_asking_is_refused(tmp_path):
    y = _burst_record(24)
    expected = _cli(tmp_path, y, "-e", "ohdev")
    result = gyronoise.davar(y, rate=100.0, estimator="ohdev")
    assert result.tracks is None and "tracks" not in expected
    _assert_trace_and_surface(result, expected)
    with pytest.raises(gyronoise.InputError) as error:
        gyronoise.davar(y, rate=100.0, estimator="ohdev", tracks="N")
    assert error.value.key == "tracks"
    assert gyronoise.davar(y, rate=100.0, estimator="ohdev", tracks="none").tracks is None


@pytest.mark.parametrize("kwargs, key", [
    ({"pid": (1.0, 2.0)}, "pid"), ({"pid": "1,2,x"}, "pid"), ({"pid": (1.0, float("nan"), 0.0)}, "pid"),
    ({"pid": ("a", 1, 2)}, "pid"), ({"set_point": float("inf")}, "set_point"),
    ({"window_bounds": (1001,)}, "window_bounds"), ({"window_bounds": (3001, 1001)}, "window_bounds"),
    ({"window_bounds": (1000, 3001)}, "window_bounds"), ({"window_bounds": "1001"}, "window_bounds"),
    ({"window_bounds": ("0s", "30s")}, "window_bounds"), ({"initial_window": 1000}, "initial_window"),
    ({"initial_window": "ten"}, "initial_window"), ({"index": "mean"}, "index"), ({"step": 0}, "step"),
    ({"step": "0.001s"}, "step"), ({"tracks": "N,N"}, "tracks"), ({"tracks": "N,X"}, "tracks"),
    ({"tracks": ""}, "tracks"), ({"window": 1001, "pid": (1.0, 2.0, 3.0)}, "window"),
    ({"window": "11s", "set_point": 0.2}, "window"), ({"window": 1001, "initial_window": 1001}, "window"),
    ({"track_confidence": 1.5}, None), ({"initial_window": 60_001}, None),
])
def test_bad_adaptive_and_track_options(kwargs, key):
    with pytest.raises(gyronoise.InputError) as error:
        gyronoise.davar(np.random.default_rng(25).normal(size=50_000), rate=100.0, **kwargs)
    if key:
        assert error.value.key == key


def test_an_angle_record_drives_the_law_by_its_first_differences(tmp_path):
    # The index of an angle record is computed on its rate (first differences over tau0,
    # as the CLI does); the degree unit is converted for the surface and the tracks.
    angle = np.concatenate([[0.0], np.cumsum(_burst_record(26)) * 0.01])
    expected = _cli(tmp_path, angle, "--input-kind", "angle", "--units", "deg", "--index", "paper")
    result = gyronoise.davar(angle, rate=100.0, input_kind="angle", units="deg", index="paper")
    _assert_trace_and_surface(result, expected)
    _assert_tracks(result.tracks, expected)
