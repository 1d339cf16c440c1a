"""Arrays in: read in place when they are float64 C-contiguous, converted once otherwise,
refused with gyronoise.InputError (a ValueError naming the argument) when they are not a
1-D array of finite real numbers; the GIL released while the engine runs."""
from __future__ import annotations

import threading
import time

import numpy as np
import pytest

import gyronoise
from gyronoise import _gyronoise


def test_a_float64_contiguous_array_is_read_at_its_own_address():
    # The engine's span is the ndarray's own buffer (no copy): _samples_address returns the
    # address samples_from hands to the engine, the very path allan() takes.
    y = np.random.default_rng(1).normal(size=1000)
    address, copied = _gyronoise._samples_address(y)
    assert address == y.__array_interface__["data"][0] and not copied
    view = y[100:900]  # a contiguous slice: still in place, at its own offset
    address, copied = _gyronoise._samples_address(view)
    assert address == y.__array_interface__["data"][0] + 100 * 8 and not copied


@pytest.mark.parametrize("make", [
    lambda y: y[::2],                       # strided
    lambda y: y.astype(np.float32),         # another real dtype
    lambda y: y.astype(">f8"),              # big-endian float64
    lambda y: list(y),                      # a list
    lambda y: tuple(y),                     # a tuple
    lambda y: (y * 1000).astype(np.int64),  # integers
])
def test_other_real_inputs_are_converted_once_and_analysed_alike(make):
    y = np.random.default_rng(2).normal(size=2000)
    data = make(y)
    _, copied = _gyronoise._samples_address(data)
    assert copied
    reference = np.asarray(data, dtype=np.float64)
    np.testing.assert_array_equal(gyronoise.allan(data)["oadev"].deviation,
                                  gyronoise.allan(reference)["oadev"].deviation)


@pytest.mark.parametrize("data, rule", [
    ([], "empty"),
    (np.array([]), "empty"),
    (np.array([1.0, np.nan, 2.0] * 10), "index 1 is not"),
    (np.array([1.0, 2.0, np.inf] * 10), "index 2 is not"),
    (np.zeros((10, 3)), "1-D"),
    (np.float64(3.0), "0-D"),
    (np.array([1.0, 2.0, None] * 10, dtype=object), "dtype object"),
    (np.array(["1", "2"] * 10), "dtype <U1"),
    ("1,2,3", "string"),
    (b"\x00" * 80, "string"),
    (np.ones(20, dtype=complex), "dtype complex128"),
    (np.ones(20, dtype=bool), "dtype bool"),
    ([[1.0, 2.0], [3.0]], "1-D array of real numbers"),
    ({"a": 1}, "dtype object"),
])
def test_bad_arrays_raise_input_error_naming_data(data, rule):
    with pytest.raises(gyronoise.InputError, match=rule) as error:
        gyronoise.allan(data)
    assert isinstance(error.value, ValueError)
    assert error.value.key == "data"


def test_nan_is_named_with_its_value_and_the_result_never_holds_one():
    with pytest.raises(gyronoise.InputError) as error:
        gyronoise.allan(np.array([0.0] * 5 + [np.nan] + [1.0] * 10))
    assert error.value.value == "nan" and "index 5" in str(error.value)
    with pytest.raises(gyronoise.InputError, match="constant"):
        gyronoise.allan(np.full(100, 0.25))  # no noise: refused, never a zero or NaN curve
    curves = gyronoise.allan(np.random.default_rng(3).normal(size=5000), estimators=("adev", "oadev", "mdev", "tdev",
                                                                                   "hdev", "ohdev", "totdev"))
    for curve in curves.values():
        for field in ("deviation", "ci_low", "ci_high", "edf"):
            assert np.all(np.isfinite(getattr(curve, field)))


def test_the_input_error_carries_its_context():
    with pytest.raises(gyronoise.InputError) as error:
        gyronoise.allan(np.ones(10), estimators="nope")
    e = error.value
    assert (e.key, e.value) == ("estimator", "nope")
    assert "unknown estimator" in e.rule and e.line == 0 and isinstance(e.source, str)
    assert str(e).startswith("'estimator': value 'nope'")


def longest_pause_of_the_main_thread(work) -> float:
    """The longest gap between two iterations of a busy loop in this thread while `work`
    runs in another thread."""
    worker = threading.Thread(target=work)
    worker.start()
    last, longest = time.perf_counter(), 0.0
    while worker.is_alive():
        now = time.perf_counter()
        longest, last = max(longest, now - last), now
    worker.join()
    return longest


def test_the_gil_is_released_while_computing():
    # With the GIL held for the whole call, the main thread could not run between the
    # worker's start and its end: its longest pause would be the whole call. Released, the
    # main thread keeps running; its longest pause is a scheduling slice (about 5 ms), far
    # below half of the call (>= 50 ms here: 2e6 samples, all seven estimators). A loaded
    # machine can stall the main thread once; a held GIL fails every attempt, so three
    # attempts keep the test able to fail and not flaky.
    y = np.random.default_rng(4).normal(size=2_000_000)
    estimators = ("adev", "oadev", "mdev", "tdev", "hdev", "ohdev", "totdev")
    start = time.perf_counter()
    gyronoise.allan(y, estimators=estimators)
    alone = time.perf_counter() - start
    assert alone > 0.05
    pauses = []
    for _ in range(3):
        pauses.append(longest_pause_of_the_main_thread(lambda: gyronoise.allan(y, estimators=estimators)))
        if pauses[-1] < alone / 2:
            break
    assert min(pauses) < alone / 2, (pauses, alone)


def test_the_gil_is_released_while_simulating():
    scenario = {"seed": 1, "sample_rate_hz": 1000, "duration_s": 10000,  # 1e7 samples, >= 0.1 s
                "axes": [{"name": "x", "noise": {"N": "1 deg/sqrt(h)", "K": "10 deg/h/sqrt(h)"}}]}
    start = time.perf_counter()
    gyronoise.simulate(scenario)
    alone = time.perf_counter() - start
    assert alone > 0.05
    pauses = []
    for _ in range(3):
        pauses.append(longest_pause_of_the_main_thread(lambda: gyronoise.simulate(scenario)))
        if pauses[-1] < alone / 2:
            break
    assert min(pauses) < alone / 2, (pauses, alone)
