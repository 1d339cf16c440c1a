#!/usr/bin/env python3
"""The seed paper's gyro from Python: simulate it, its OADEV with intervals, the fit, and a
200-trial coverage study of the fit's intervals, drawn in one picture.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python_example.py [--out DIR]
        [--trials 200] [--threads 2]

Writes DIR/python_example.png (default: the current directory) and prints the fitted
coefficients and the coverage of their 95 % intervals. The picture in the README is
docs/img/python_example.png, made by this script with the defaults.
"""
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import gyronoise  # noqa: E402

SCENARIO = pathlib.Path(__file__).resolve().parent.parent / "scenarios" / "pid_davar_paper_static.yaml"
RAD_S_TO_DEG_H = 180.0 / np.pi * 3600.0  # the truth's expected ADEV is in rad/s
# truth.json's key of each coefficient in the fit's conventional unit
TRUTH_KEY = {"Q": "Q_arcsec", "N": "N_deg_per_sqrt_h", "B": "B_deg_per_h",
             "K": "K_deg_per_h_sqrt_h", "R": "R_deg_per_h2"}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", type=pathlib.Path, default=pathlib.Path("."))
    parser.add_argument("--trials", type=int, default=200)
    parser.add_argument("--threads", type=int, default=2)
    args = parser.parse_args()

    # 1. One record of the paper's gyro (100 Hz, 600 s) and what was generated.
    sim = gyronoise.simulate(SCENARIO)
    rate = sim.samples["x"]  # rad/s
    segment = sim.truth["axes"][0]["segments"][0]  # one stationary segment
    expected = segment["expected_adev"]

    # 2. Its overlapping ADEV with 68.3 % intervals, in deg/h, and the fitted N, B, K.
    curve = gyronoise.allan(rate, rate=sim.rate, estimators="oadev", output_units="deg/h")["oadev"]
    fit = gyronoise.fit(curve, confidence=0.95)
    for term, c in fit.coefficients.items():
        if c.fitted:
            print(f"{term}: {c.value:.4g} {c.unit}  95 % interval [{c.ci_low:.4g}, {c.ci_high:.4g}]"
                  f"  truth {segment[TRUTH_KEY[term]]:.4g}")

    # 3. How often do those 95 % intervals hold the truth? 200 records, ceres's fit.
    def progress(done, total):
        if done % 50 == 0 or done == total:
            print(f"  trial {done} / {total}")

    study = gyronoise.validate(SCENARIO, trials=args.trials, methods=["ceres"], confidence=0.95,
                               keep_trials=False, progress=progress, threads=args.threads)
    scored = [c for c in study["methods"][0]["coefficients"] if c["intervals"] > 0]
    for c in scored:
        low, high = c["coverage_clopper_pearson_95"]
        print(f"{c['term']} coverage: {100 * c['coverage']:.1f} % "
              f"(95 % CI {100 * low:.1f}-{100 * high:.1f} %, {c['intervals']} intervals)")

    # 4. The picture: the curve with its intervals and the truth; the coverage.
    figure, (left, right) = plt.subplots(1, 2, figsize=(11, 4.2),
                                         gridspec_kw={"width_ratios": [1.6, 1]})
    below = curve.deviation - curve.ci_low
    above = curve.ci_high - curve.deviation
    left.errorbar(curve.tau_s, curve.deviation, yerr=[below, above], fmt="o", ms=3, capsize=2,
                  label="OADEV, 68.3 % interval")
    left.plot([p["tau_s"] for p in expected],
              [p["adev_rad_per_s"] * RAD_S_TO_DEG_H for p in expected], "k-", lw=1,
              label="truth: expected ADEV")
    left.set(xscale="log", yscale="log", xlabel="tau (s)", ylabel=f"deviation ({curve.unit})",
             title="Paper gyro, 600 s at 100 Hz")
    left.grid(True, which="both", alpha=0.3)
    left.legend()

    terms = [f"{c['term']}\n{c['intervals']} intervals" for c in scored]
    coverage = np.array([c["coverage"] for c in scored])
    bounds = np.array([c["coverage_clopper_pearson_95"] for c in scored])
    right.errorbar(terms, 100 * coverage, yerr=[100 * (coverage - bounds[:, 0]),
                                                100 * (bounds[:, 1] - coverage)],
                   fmt="s", capsize=4, label="coverage (Clopper-Pearson 95 %)")
    right.axhline(95.0, color="k", lw=1, ls="--", label="nominal 95 %")
    right.set(ylim=(80, 100), ylabel="intervals holding the truth (%)",
              title=f"ceres's 95 % intervals, {args.trials} trials")
    right.legend(loc="lower right")
    figure.tight_layout()

    args.out.mkdir(parents=True, exist_ok=True)
    picture = args.out / "python_example.png"
    figure.savefig(picture, dpi=110)
    print(f"wrote {picture}")


if __name__ == "__main__":
    main()
