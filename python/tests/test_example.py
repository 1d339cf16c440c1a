"""examples/python_example.py runs headless, as a person would run it, and says true things.

The script runs in a fresh process (matplotlib's Agg backend, PYTHONPATH as the tests
have it) into a temporary directory, with its default 200 trials. It must exit 0,
write a PNG, print the fitted N with an interval that holds the scenario's N, and a
coverage of N's 95 % intervals consistent with 95 %: with 200 trials the coverage's
binomial standard deviation is sqrt(0.95 * 0.05 / 200) = 1.54 %, so the check is
95 % +- 4 standard deviations (88.8 % .. 100 %); a fit whose intervals were half as
wide would cover about 66 % and fail it.

Under the sanitizer pass of scripts/test (the module preloaded with ASan in a Debug
build, tens of times slower) the script runs 20 trials and only its run and picture
are checked.
"""
import os
import pathlib
import re
import subprocess
import sys

SOURCE = pathlib.Path(os.environ.get("GYRONOISE_SOURCE_DIR",
                                     pathlib.Path(__file__).resolve().parents[2]))
EXAMPLE = SOURCE / "examples" / "python_example.py"
PAPER_N_DEG_SQRT_H = 1.72  # scenarios/pid_davar_paper_static.yaml
SANITIZED = "libasan" in os.environ.get("LD_PRELOAD", "")


def test_example_runs_headless_and_draws(tmp_path):
    env = dict(os.environ, MPLBACKEND="Agg")
    env.pop("DISPLAY", None)
    trials = ["--trials", "20"] if SANITIZED else []
    done = subprocess.run([sys.executable, str(EXAMPLE), "--out", str(tmp_path)] + trials, env=env,
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    picture = tmp_path / "python_example.png"
    assert picture.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert picture.stat().st_size > 20_000  # two panels with data, not an empty canvas

    fitted = re.search(r"^N: (\S+) deg/sqrt\(h\)\s+95 % interval \[(\S+), (\S+)\]\s+truth (\S+)$",
                       done.stdout, re.M)
    assert fitted, done.stdout
    value, low, high, truth = map(float, fitted.groups())
    assert truth == PAPER_N_DEG_SQRT_H
    assert low <= value <= high
    assert low <= PAPER_N_DEG_SQRT_H <= high  # this seed's record (the scenario's own)

    if SANITIZED:
        return
    coverage = re.search(r"^N coverage: (\S+) % \(95 % CI (\S+)-(\S+) %, (\d+) intervals\)$",
                         done.stdout, re.M)
    assert coverage, done.stdout
    assert int(coverage.group(4)) >= 190  # N is resolved in (nearly) every trial
    assert 88.8 <= float(coverage.group(1)) <= 100.0
