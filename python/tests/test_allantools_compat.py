"""gyronoise.allantools against allantools itself and against Stable32.

1. The layer returns what allantools 2024.06 returns (tests/data/allantools/*.json,
   written by scripts/allantools-reference) for its seven functions, every stored tau
   argument and both data types, to 1e-10 relative in taus, devs, errors and ns. The
   two compute the same sums in a different order (allantools: numpy's pairwise sums
   of whole arrays; the engine: fixed 4096-term chunks in 8 lanes, a running sum for
   MDEV), so they differ by rounding only: a few hundred ulp on these records, far
   below 1e-10 (the issue's bound); a wrong term count, grid or normalisation would
   be off by more than 1e-3.
2. Every case docs/allantools-compat.md lists where allantools and Stable32 disagree is
   shown on the shipped Stable32 tables (tests/data/reference), with the numbers quoted
   in that document.
"""
import json
import os
import pathlib

import numpy as np
import pytest

import gyronoise
import gyronoise.allantools as allantools

SOURCE = pathlib.Path(os.environ.get("GYRONOISE_SOURCE_DIR",
                                     pathlib.Path(__file__).resolve().parents[2]))
DATA = SOURCE / "tests" / "data"
REFERENCE = DATA / "reference"
FUNCTIONS = ("adev", "oadev", "mdev", "tdev", "hdev", "ohdev", "totdev")
RELATIVE = 1e-10


def column(path):
    return np.loadtxt(path, comments="#", dtype=np.float64).ravel()


def phase_dat():
    return column(REFERENCE / "stable32-phasedat" / "PHASE.DAT")


# The input of each stored data set, rebuilt as the generating script built it.
INPUTS = {
    "phase_dat": phase_dat,
    "phase_dat_freq": lambda: np.diff(phase_dat()),
    "phase_dat_rate10": phase_dat,
    "nbs14_10": lambda: column(REFERENCE / "nbs14" / "nbs14_10_phase.txt"),
    "pink_frequency": lambda: column(REFERENCE / "stable32-pink-frequency" / "pink_frequency.txt"),
}


def stored_runs():
    for path in sorted((DATA / "allantools").glob("*.json")):
        document = json.loads(path.read_text())
        for run in document["runs"]:
            yield pytest.param(document, run,
                               id=f"{document['data_set']}-{run['function']}-{run['grid']}")


def test_every_data_set_and_function_is_stored():
    sets = {json.loads(p.read_text())["data_set"]: json.loads(p.read_text())
            for p in (DATA / "allantools").glob("*.json")}
    assert set(sets) == set(INPUTS)
    for document in sets.values():
        assert document["allantools_version"] == "2024.06"
        assert {run["function"] for run in document["runs"]} == set(FUNCTIONS)
    assert {sets[s]["data_type"] for s in sets} == {"phase", "freq"}


@pytest.mark.parametrize("document,run", stored_runs())
def test_same_outputs_as_allantools(document, run):
    data = INPUTS[document["data_set"]]()
    function = getattr(allantools, run["function"])
    call = dict(rate=document["rate"], data_type=document["data_type"], taus=run["taus_arg"])
    if "raises" in run:
        assert run["raises"] == "UserWarning"
        with pytest.raises(UserWarning):
            function(data, **call)
        return
    taus, devs, errors, ns = function(data, **call)
    for name, ours in (("taus", taus), ("devs", devs), ("errors", errors), ("ns", ns)):
        theirs = np.asarray(run[name])
        assert ours.dtype == np.float64, name
        assert ours.shape == theirs.shape, name
        np.testing.assert_allclose(ours, theirs, rtol=RELATIVE, atol=0, err_msg=name)


def test_numpy_array_list_and_tuple_give_the_same():
    x = phase_dat()
    reference = allantools.oadev(x, taus=[1, 10, 100])
    for data in (list(x), tuple(x), np.asfortranarray(x[::-1])[::-1]):
        for ours, theirs in zip(allantools.oadev(data, taus=np.array([1.0, 10.0, 100.0])), reference):
            np.testing.assert_array_equal(ours, theirs)


# ---- where allantools and Stable32 disagree (docs/allantools-compat.md) ----

def stable32(name, folder="stable32-phasedat"):
    """A Stable32 table: columns AF, tau, #, alpha, min sigma, sigma, max sigma."""
    return np.loadtxt(REFERENCE / folder / name, comments="#", ndmin=2)


def at(values, where, of):
    """values at the positions of `where` inside the sorted array `of`."""
    index = np.searchsorted(of, where)
    assert np.array_equal(of[index], where)
    return values[index]


STOP_DIVISOR = {"adev": 5, "oadev": 4, "mdev": 4, "tdev": 4, "hdev": 5, "ohdev": 4, "totdev": 2}


@pytest.mark.parametrize("function", FUNCTIONS)
def test_agreement_where_both_compute(function):
    # Same deviations and term counts wherever both give a point: Stable32 prints five
    # significant digits, so it is within 5e-5 relative of the exact value (half a unit
    # of the fifth digit over a mantissa >= 1).
    table = stable32(f"phase_dat_{function}_octave.txt")
    taus, devs, _, ns = getattr(allantools, function)(phase_dat(), taus="octave")
    np.testing.assert_allclose(at(devs, table[:, 1], taus), table[:, 5], rtol=5e-5)
    np.testing.assert_array_equal(at(ns, table[:, 1], taus), table[:, 2])


@pytest.mark.parametrize("function", FUNCTIONS)
def test_octave_grid_runs_past_stable32s_stop(function):
    # Stable32 stops at m <= floor((N - 2) / k) (k = 5 adev/hdev, 4, 2 totdev); allantools
    # keeps every m with two terms. PHASE.DAT (N = 1001): allantools adds m = 256 (adev,
    # oadev, mdev, tdev, ohdev) and m = 512 (totdev); hdev's 256 has one term.
    table = stable32(f"phase_dat_{function}_octave.txt")
    taus, _, _, ns = getattr(allantools, function)(phase_dat(), taus="octave")
    extra = taus[len(table):]
    assert np.array_equal(taus[:len(table)], table[:, 1])
    assert np.all(extra > (1001 - 2) // STOP_DIVISOR[function])
    assert np.all(ns >= 2)
    expected_extra = {"hdev": [], "totdev": [512.0]}.get(function, [256.0])
    assert extra.tolist() == expected_extra
    # gyronoise's own octave grid is Stable32's.
    curve = gyronoise.allan(phase_dat(), input_kind="angle", units="s", estimators=(function,),
                            taus="octave", noise_id=0)[function]
    assert np.array_equal(curve.tau_s, table[:, 1])


@pytest.mark.parametrize("function,ours,stable", [
    ("adev", 333, 125), ("oadev", 499, 139), ("mdev", 333, 139), ("tdev", 333, 139),
    ("hdev", 250, 125), ("ohdev", 333, 139), ("totdev", 1000, 185)])
def test_all_grid_is_not_thinned(function, ours, stable):
    # allantools' "all" is every m; Stable32 thins it (m <- m + 1 + floor(m / 71)) and
    # stops at its divisor. Every Stable32 point is among allantools' and agrees.
    table = stable32(f"phase_dat_{function}.txt")
    taus, devs, _, ns = getattr(allantools, function)(phase_dat(), taus="all")
    assert (len(taus), len(table)) == (ours, stable)
    assert np.array_equal(taus[:71], np.arange(1.0, 72.0))
    np.testing.assert_allclose(at(devs, table[:, 1], taus), table[:, 5], rtol=5e-5)
    np.testing.assert_array_equal(at(ns, table[:, 1], taus), table[:, 2])


def half_width(table):
    return (table[:, 6] - table[:, 4]) / 2.0


def test_error_column_is_not_stable32s_interval():
    # allantools' error is dev / sqrt(ns), the same for every noise type; Stable32's
    # 68.3 % bounds come from the chi-square with the Greenhall-Riley EDF of the noise it
    # identified. On the pink-frequency set (flicker FM at long taus) at tau = 2048 s:
    # allantools 1.30 % of the deviation, Stable32's half-width 37.2 %; at 1 s 1.00 %
    # against 0.74 %.
    table = stable32("s32_oadev_octave.txt", "stable32-pink-frequency")
    y = column(REFERENCE / "stable32-pink-frequency" / "pink_frequency.txt")
    taus, devs, errors, ns = allantools.oadev(y, data_type="freq", taus="octave")
    np.testing.assert_allclose(errors, devs / np.sqrt(ns), rtol=1e-15)
    ours = at(errors / devs, table[:, 1], taus)
    theirs = half_width(table) / table[:, 5]
    assert ours[0] == pytest.approx(0.0100005, rel=1e-5)
    assert theirs[0] == pytest.approx(0.00743, rel=2e-3)
    assert ours[-1] == pytest.approx(0.0130134, rel=1e-5)
    assert theirs[-1] == pytest.approx(0.3717, rel=1e-3)
    # gyronoise.allan gives Stable32's interval, not allantools' error.
    curve = gyronoise.allan(y, input_kind="rate", units="1", taus="octave",
                            noise_id="stable32", edf_model="stable32")["oadev"]
    np.testing.assert_allclose(curve.ci_low, table[:, 4], rtol=2e-3)
    np.testing.assert_allclose(curve.ci_high, table[:, 6], rtol=2e-3)


def test_totdev_error_ignores_tau():
    # allantools' TOTDEV error is dev / sqrt(N - 2) at every tau (ns = N - 2 = 999 on
    # PHASE.DAT, the same "#" Stable32 prints), 3.16 % of the deviation; Stable32's
    # half-width grows from 1.82 % at 1 s to 34.4 % at 256 s (TOTDEV's EDF falls as
    # N / m).
    table = stable32("phase_dat_totdev_octave.txt")
    taus, devs, errors, ns = allantools.totdev(phase_dat(), taus="octave")
    assert np.all(ns == 999.0) and np.all(table[:, 2] == 999.0)
    np.testing.assert_allclose(errors / devs, 1.0 / np.sqrt(999.0), rtol=1e-14)
    relative = half_width(table) / table[:, 5]
    assert relative[0] == pytest.approx(0.0182, rel=1e-2)
    assert relative[-1] == pytest.approx(0.344, rel=1e-2)


def test_totdev_defined_to_m_n_minus_1():
    # The reflected record has N - 2 points at each end, so allantools computes TOTDEV up
    # to m = N - 1 (PHASE.DAT: 1000 taus); Stable32 stops at floor((N - 2) / 2) = 499,
    # gyronoise.allan's listed taus at (N - 1) / 2 = 500.
    taus, devs, _, _ = allantools.totdev(phase_dat(), taus="all")
    assert taus[-1] == 1000.0 and len(taus) == 1000
    assert np.all(np.isfinite(devs)) and np.all(devs > 0)
    with pytest.raises(gyronoise.InputError):
        gyronoise.allan(phase_dat(), input_kind="angle", units="s", estimators="totdev",
                        taus=[501.0], noise_id=0)


def test_nbs14_short_record_taus_stable32_omits():
    # On the NBS14 10-point set Stable32 stops adev and hdev at m = 1 (floor(8 / 5));
    # allantools gives m = 2 too, and its values are NIST SP 1065's published ones
    # (7 significant digits: 5e-7 relative).
    published = {line.split()[0]: [float(v) for v in line.split()[1:]]
                 for line in (REFERENCE / "nbs14" / "nbs14_10_deviations.txt").read_text().splitlines()
                 if line.strip() and not line.startswith("#")}
    x = column(REFERENCE / "nbs14" / "nbs14_10_phase.txt")
    for function in FUNCTIONS:
        taus, devs, _, _ = getattr(allantools, function)(x, taus=[1, 2])
        assert taus.tolist() == [1.0, 2.0]
        np.testing.assert_allclose(devs, published[function], rtol=5e-7, err_msg=function)
    assert (10 - 2) // STOP_DIVISOR["adev"] == 1


def test_frequency_data_same_points_as_phase():
    # data_type="freq": N frequency points integrate to N + 1 phase points (x_0 = 0), so
    # the grid and the counts are those of the phase; Stable32's frequency tables count
    # the same way (pink set, 10,000 points: "#" 9999 at m = 1).
    x = phase_dat()
    for function in FUNCTIONS:
        from_phase = getattr(allantools, function)(x, taus="octave")
        from_freq = getattr(allantools, function)(np.diff(x), data_type="freq", taus="octave")
        for a, b in zip(from_phase, from_freq):
            np.testing.assert_allclose(a, b, rtol=1e-10)
    table = stable32("s32_oadev_octave.txt", "stable32-pink-frequency")
    y = column(REFERENCE / "stable32-pink-frequency" / "pink_frequency.txt")
    taus, _, _, ns = allantools.oadev(y, data_type="freq", taus="octave")
    np.testing.assert_array_equal(at(ns, table[:, 1], taus), table[:, 2])
    assert taus[-1] == 4096.0 and table[-1, 1] == 2048.0  # past Stable32's stop again


def test_listed_taus_rounded_where_gyronoise_refuses():
    # allantools rounds a listed tau to the nearest multiple of tau0 (half to even) and
    # drops those out of range; gyronoise.allan refuses both.
    taus, _, _, _ = allantools.oadev(phase_dat(), taus=[0.4, 2.5, 3.5, 5000])
    assert taus.tolist() == [2.0, 4.0]
    with pytest.raises(gyronoise.InputError):
        gyronoise.allan(phase_dat(), input_kind="angle", units="s", taus=[2.5], noise_id=0)


# ---- bad input: gyronoise.InputError where allantools returns NaN or zeros ----
# (an empty array, NaN inside, 2-D, strings, a constant frequency or phase, a phase at a
# constant rate, 5 phase points where the engine's OADEV needs 6: allantools returns NaN
# deviations, zeros, a numpy error, or computes)

@pytest.mark.parametrize("data,data_type", [
    ([], "phase"), ([1.0, np.nan, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0], "phase"),
    ([1.0, 2.0, np.nan, 4.0, 5.0, 6.0, 7.0, 8.0], "freq"), ([[1.0, 2.0], [3.0, 4.0]], "phase"),
    (["a", "b"], "phase"), (np.full(50, 3.0), "freq"), (np.full(50, 3.0), "phase"),
    (np.arange(50.0), "phase"), ([0.0, 1.0, 3.0, 2.0, 5.0], "phase")])
def test_bad_data_raise_input_error(data, data_type):
    with pytest.raises(gyronoise.InputError) as error:
        allantools.oadev(data, data_type=data_type)
    assert isinstance(error.value, ValueError)
    assert error.value.key or error.value.source  # names the argument (or "array")


def test_bad_arguments_raise_input_error():
    x = phase_dat()
    for call in (dict(data_type="time"), dict(rate=0.0), dict(rate=np.nan), dict(taus="weekly"),
                 dict(taus=[1.0, np.inf])):
        with pytest.raises(gyronoise.InputError):
            allantools.adev(x, **call)


def test_freq_nan_at_the_ends_trimmed_as_allantools():
    y = np.diff(phase_dat())
    padded = np.concatenate(([np.nan, np.nan], y, [np.nan]))
    for a, b in zip(allantools.mdev(padded, data_type="freq"), allantools.mdev(y, data_type="freq")):
        np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("function", FUNCTIONS)
def test_docstrings_state_units(function):
    doc = getattr(allantools, function).__doc__
    for unit in ("phase in s", "Hz", "taus in s", "taus s"):
        assert unit in doc, (function, unit)
