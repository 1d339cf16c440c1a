#!/usr/bin/env python3
"""Writes the seed corpus of each fuzz target, tests/fuzz/corpus/<target>/seed_*, from
the project's own small test files and scenarios (and a few formula-made inputs).

A seed is one option byte (each target's .cpp says what its bits choose) followed by
the file's bytes. Run it again after adding a test file; inputs the fuzzer found are
kept beside the seeds (min_*, merged with -merge=1, see README.md) and left alone here.
"""
import math
import pathlib
import struct

ROOT = pathlib.Path(__file__).resolve().parents[2]
CORPUS = ROOT / "tests" / "fuzz" / "corpus"


def write(target, name, option_byte, content):
    folder = CORPUS / target
    folder.mkdir(parents=True, exist_ok=True)
    (folder / f"seed_{name}").write_bytes(bytes([option_byte]) + content)


# fuzz_record_csv option bits: 0-1 format/source (0 auto .csv, 1 csv, 2 text, 3 auto
# stdin), 2 angle, 3 --rate 100, 4-5 data column, 6 --time-column none, 7 unit + 2 threads.
RECORD_OPTIONS = {".csv": [0x00, 0x01, 0x83], ".txt": [0x02, 0x0A, 0x8A]}
for path in sorted((ROOT / "tests" / "data" / "records").iterdir()):
    if path.suffix not in RECORD_OPTIONS:
        continue
    for option in RECORD_OPTIONS[path.suffix]:
        write("fuzz_record_csv", f"{path.stem}_{option:02x}", option, path.read_bytes())
# Over 1001 rows, so that option bit 7 reaches the two-thread parser.
rows = "".join(f"{0.001 * math.sin(0.1 * i):.6g}\n" for i in range(1100))
write("fuzz_record_csv", "long_single_column_8a", 0x8A, ("rate\n" + rows).encode())

# fuzz_record_f64 option bits: 0-1 rate (100, 1, 1e308, 3e-300 Hz), 2 angle, 3 format
# f64 (else auto by the name), 4 unit, 5-6 data column, 7 through a file.
samples = [0.001 * math.sin(0.3 * i) + 1e-4 * i for i in range(32)]
f64 = struct.pack(f"<{len(samples)}d", *samples)
for option in (0x00, 0x08, 0x0C, 0x18, 0x88, 0x02, 0x03):
    write("fuzz_record_f64", f"sine32_{option:02x}", option, f64)
write("fuzz_record_f64", "nan_08", 0x08, f64[:64] + struct.pack("<d", math.nan) + f64[72:])
write("fuzz_record_f64", "odd_size_08", 0x08, f64[:61])
write("fuzz_record_f64", "one_sample_08", 0x08, f64[:8])

# fuzz_curve option bits: 0-1 unit ("", deg/h, rad/s, arcsec), 2-3 estimator ("", oadev,
# adev, totdev), 4-5 duration (none, 100 s, 1e300, 1e-300), 6-7 tau0 (none, 0.01, ...).
CURVES = {
    "oadev_n": (0x01, "tau_s,deviation,n\n0.01,2.0,999\n0.02,1.5,997\n0.04,1.0,993\n"),
    "allan_csv": (0x00, "estimator,unit,tau_s,m,n,deviation,ci_low,ci_high,edf,alpha\n"
                        "oadev,rad/s,0.1,1,98,0.01,0.009,0.011,80,0\n"
                        "oadev,rad/s,0.2,2,96,0.007,0.006,0.008,40,0\n"
                        "mdev,rad/s,0.1,1,98,0.01,0.009,0.011,80,0\n"
                        "mdev,rad/s,0.2,2,95,0.006,0.005,0.007,30,0\n"),
    "text_bom_crlf": (0x00, "\ufeff# a curve\r\ntau deviation[deg/s] edf\r\n\r\n1 0.5 100\r\n"
                            "# x\r\n2 0.4 50\r\n"),
    "duration": (0x11, "tau,adev\n0.01,3e-3\n0.1,1e-3\n1,4e-4\n10,3e-4\n"),
    "tau0_m": (0x41, "tau_s m sigma\n0.01 1 2.0\n0.1 10 0.7\n1 100 0.3\n"),
    "totdev_n": (0x0D, "tau_s,deviation,n,unit\n1,0.5,998,deg/h\n2,0.4,998,deg/h\n"),
    "adev_n": (0x09, "tau_s,deviation,n\n1,0.5,998\n2,0.4,498\n4,0.3,248\n"),
}
for name, (option, text) in CURVES.items():
    write("fuzz_curve", name, option, text.encode())

# fuzz_scenario_yaml option bits: 0 --seed, 1 which seed (7, 2^64-1), 2-3 --duration
# (none, 10 s, 1e-9 s, 1e300 s).
for folder in (ROOT / "scenarios", ROOT / "tests" / "data" / "scenarios"):
    for path in sorted(folder.glob("*.yaml")):
        write("fuzz_scenario_yaml", f"{folder.name}_{path.stem}", 0x00, path.read_bytes())
write("fuzz_scenario_yaml", "three_axis_overrides",
      0x05, (ROOT / "scenarios" / "three_axis.yaml").read_bytes())
