#!/usr/bin/env python3
"""gyronoise.allantools.oadev against allantools.oadev, in one Python process.

    PYTHONPATH=build/release/python /usr/bin/python3 bench/python_vs_allantools.py \\
        ALLANTOOLS_SOURCE_TREE [--samples 10000000] [--rate 100] [--repeats 3]

The call of the issue (docs/performance.md, "allantools compatibility layer"): OADEV at
octave taus of 10^7 fractional-frequency samples, `oadev(y, rate=100, data_type="freq",
taus="octave")`, the same array given to both. The sides alternate, --repeats times
each; the best wall time and the best CPU time (time.process_time) of each side are
printed with the ratio allantools / gyronoise. The machine's load average is printed
before and after: other processes stretch both sides' wall times.

ALLANTOOLS_SOURCE_TREE is the directory holding the `allantools` package (e.g. `git
archive` of github.com/aewallin/allantools unpacked); allantools is imported from there
only, and is no part of the project. The samples are white noise from numpy's
default_rng(seed 12): the work of both sides does not depend on the values.
"""
import argparse
import os
import pathlib
import sys
import time

import numpy as np


def timed(call, repeats):
    """(best wall s, best CPU s, last result) of `repeats` calls."""
    wall, cpu, result = float("inf"), float("inf"), None
    for _ in range(repeats):
        w0, c0 = time.perf_counter(), time.process_time()
        result = call()
        wall = min(wall, time.perf_counter() - w0)
        cpu = min(cpu, time.process_time() - c0)
    return wall, cpu, result


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("allantools", type=pathlib.Path, help="directory holding the allantools package")
    parser.add_argument("--samples", type=int, default=10_000_000)
    parser.add_argument("--rate", type=float, default=100.0)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()

    sys.path.insert(0, str(args.allantools.resolve()))
    import allantools  # noqa: E402  (the given tree)
    import gyronoise  # noqa: E402
    import gyronoise.allantools as layer  # noqa: E402

    y = np.random.default_rng(12).standard_normal(args.samples)
    call = dict(rate=args.rate, data_type="freq", taus="octave")
    print(f"load average before: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
    print(f"allantools {allantools.__version__} from {pathlib.Path(allantools.__file__).parent}; "
          f"gyronoise {gyronoise.__version__}; numpy {np.__version__}")
    print(f"oadev of {args.samples} frequency samples, rate {args.rate:g} Hz, octave taus, "
          f"best of {args.repeats}")

    ours_wall, ours_cpu, ours = float("inf"), float("inf"), None
    theirs_wall, theirs_cpu, theirs = float("inf"), float("inf"), None
    for _ in range(args.repeats):  # alternate, so that a change of load hits both
        w, c, ours = timed(lambda: layer.oadev(y, **call), 1)
        ours_wall, ours_cpu = min(ours_wall, w), min(ours_cpu, c)
        w, c, theirs = timed(lambda: allantools.oadev(y, **call), 1)
        theirs_wall, theirs_cpu = min(theirs_wall, w), min(theirs_cpu, c)

    for name, a, b in zip(("taus", "devs", "errors", "ns"), ours, theirs):
        if a.shape != b.shape:
            sys.exit(f"{name}: {a.shape} points against allantools' {b.shape}")
    worst = max(float(np.max(np.abs(a / b - 1.0))) for a, b in zip(ours, theirs))
    print(f"taus: {len(ours[0])}; largest relative difference of the four arrays: {worst:.2e}")
    print(f"gyronoise.allantools.oadev  wall {ours_wall * 1e3:9.1f} ms   CPU {ours_cpu * 1e3:9.1f} ms")
    print(f"allantools.oadev            wall {theirs_wall * 1e3:9.1f} ms   CPU {theirs_cpu * 1e3:9.1f} ms")
    print(f"ratio allantools / gyronoise: wall {theirs_wall / ours_wall:.1f}x, "
          f"CPU {theirs_cpu / ours_cpu:.1f}x (goal >= 20x)")
    print(f"load average after: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")


if __name__ == "__main__":
    main()
