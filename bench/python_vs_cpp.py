#!/usr/bin/python3
"""The Python module against the same work in C++, in one run (docs/performance.md,
"Python module").

    PYTHONPATH=build/release/python /usr/bin/python3 bench/python_vs_cpp.py \\
        [--build build/release] [--rounds 3] [--repetitions 5]

Times, in this Python process, gyronoise.allan(y, rate=100) (OADEV at octave taus, 1e7
white rate samples, one thread), gyronoise.deviations(y, rate=100) (the same without
intervals) and gyronoise.simulate of scenarios/pid_davar_paper_static.yaml
(600 s at 100 Hz), and runs bench/bench_python_reference (the same calls from C++) between
them, in alternating rounds so that both sides see the same machine load. Prints the
medians of wall and CPU time (CPU time: of this process for Python, of the benchmark for
C++; it is the fairer figure on a loaded machine), the ratios and the issue's targets:
allan (and deviations) at most 5 % slower than C++, simulate at most 10 ms more than C++.
"""
from __future__ import annotations

import argparse
import json
import pathlib
import statistics
import subprocess
import sys
import time

import numpy as np

import gyronoise

SOURCE = pathlib.Path(__file__).resolve().parents[1]
SCENARIO = SOURCE / "scenarios" / "pid_davar_paper_static.yaml"


def time_python(call, repetitions: int) -> tuple[list[float], list[float]]:
    call()  # warm-up: first-touch of pages, imports
    wall, cpu = [], []
    for _ in range(repetitions):
        w, c = time.perf_counter(), time.process_time()
        call()
        wall.append(time.perf_counter() - w)
        cpu.append(time.process_time() - c)
    return wall, cpu


def time_cpp(binary: pathlib.Path, name: str, repetitions: int) -> tuple[list[float], list[float]]:
    done = subprocess.run([str(binary), f"--benchmark_filter=^{name}/", f"--benchmark_repetitions={repetitions}",
                           "--benchmark_format=json", "--benchmark_report_aggregates_only=false"],
                          capture_output=True, text=True, cwd=SOURCE, check=True)
    runs = [b for b in json.loads(done.stdout)["benchmarks"] if b.get("run_type") == "iteration"]
    scale = {"ms": 1e-3, "us": 1e-6, "ns": 1e-9, "s": 1.0}
    return ([b["real_time"] * scale[b["time_unit"]] for b in runs],
            [b["cpu_time"] * scale[b["time_unit"]] for b in runs])


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default=str(SOURCE / "build" / "release"))
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--repetitions", type=int, default=5)
    args = parser.parse_args()
    binary = pathlib.Path(args.build) / "bench" / "bench_python_reference"
    if not binary.exists():
        sys.exit(f"{binary} is not built (cmake --build {args.build} --target bench_python_reference)")

    y = np.random.default_rng(20240611).normal(0.02, 0.1, 10_000_000)
    cases = {
        "allan": (lambda: gyronoise.allan(y, rate=100.0), "BM_AllanOadevOctave", args.repetitions),
        "deviations": (lambda: gyronoise.deviations(y, rate=100.0), "BM_DeviationsOadevOctave", args.repetitions),
        "simulate": (lambda: gyronoise.simulate(SCENARIO), "BM_SimulatePaper", 4 * args.repetitions),
    }
    samples = {k: {"py_wall": [], "py_cpu": [], "cpp_wall": [], "cpp_cpu": []} for k in cases}
    for _ in range(args.rounds):
        for key, (call, bench, repetitions) in cases.items():
            wall, cpu = time_cpp(binary, bench, repetitions)
            samples[key]["cpp_wall"] += wall
            samples[key]["cpp_cpu"] += cpu
            wall, cpu = time_python(call, repetitions)
            samples[key]["py_wall"] += wall
            samples[key]["py_cpu"] += cpu

    print(f"gyronoise {gyronoise.__version__}: module against bench_python_reference, "
          f"{args.rounds} rounds x {args.repetitions} repetitions, medians")
    print(f"{'work':<12}{'clock':<6}{'Python':>12}{'C++':>12}{'ratio':>8}{'diff':>11}  target")
    for key, s in samples.items():
        for clock in ("wall", "cpu"):
            py, cpp = statistics.median(s[f"py_{clock}"]), statistics.median(s[f"cpp_{clock}"])
            if key in ("allan", "deviations"):
                target = f"ratio <= 1.05: {'met' if py / cpp <= 1.05 else 'MISSED'}"
            else:
                target = f"diff <= 10 ms: {'met' if py - cpp <= 0.010 else 'MISSED'}"
            print(f"{key:<12}{clock:<6}{py * 1e3:>10.1f}ms{cpp * 1e3:>10.1f}ms{py / cpp:>8.3f}"
                  f"{(py - cpp) * 1e3:>9.1f}ms  {target}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
