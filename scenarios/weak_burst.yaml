# A weaker disturbance than the seed paper's shaker bursts (issue 11's target): the
# paper's static reference gyro (pid_davar_paper_static.yaml: Zhang et al., "PID-DAVAR",
# Micromachines 2023, 14, 792, Table 3: N = 1.72 deg/sqrt(h), B = 18.89 deg/h,
# K = 102.28 deg/h^1.5; 100 Hz) over 300 s, with three bursts that raise N alone by a
# factor 1.5 (white-noise variance x 2.25) and add no sinusoid:
#  * 20 s from 50 s, 10 s from 130 s, 5 s from 210 s (ends at 70, 140 and 215 s);
#  * abrupt edges (ramp_s 0), so each reference edge is the scheduled time itself
#    (docs/dynamic-validation.md, "Reference edges");
#  * amplitude 0 deg/s: a burst must name a sinusoid; a zero amplitude adds none, and
#    its frequency is then irrelevant;
#  * B and K unchanged: only the white noise rises.
# scripts/contrast-sweep rewrites the factor (1.1 to 3) to measure how each detector
# degrades with the contrast (docs/dynamic-validation.md, "Weaker disturbances").
name: weak_burst
description: Table 3 gyro with three N x 1.5 bursts (20, 10, 5 s), no sinusoid, 100 Hz, 300 s
sample_rate_hz: 100
duration_s: 300
seed: 20261222
flicker: exact
axes:
  - name: x
    noise:
      N: 1.72 deg/sqrt(h)
      B: 18.89 deg/h
      K: 102.28 deg/h/sqrt(h)
timeline:
  - type: burst
    start_s: 50
    duration_s: 20
    frequency_hz: 60
    amplitude: 0 deg/s
    noise:
      N: {factor: 1.5}
  - type: burst
    start_s: 130
    duration_s: 10
    frequency_hz: 60
    amplitude: 0 deg/s
    noise:
      N: {factor: 1.5}
  - type: burst
    start_s: 210
    duration_s: 5
    frequency_hz: 60
    amplitude: 0 deg/s
    noise:
      N: {factor: 1.5}
