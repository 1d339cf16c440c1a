# TRAINING ONLY: one of the records `gyronoise tune-pid` tunes the PID-DAVAR gains on
# (docs/pid-tuning.md). It must differ from every scored scenario (scenarios/*.yaml):
# gains tuned on the record they are scored on would be scored on their own noise.
#
# The seed paper's gyro (its Table 3, as scenarios/pid_davar_paper_vibration.yaml) with
# four SHORT bursts at other times, frequencies and amplitudes than the paper's shaker
# schedule: 8 s to 20 s, from a faint one (0.4 deg/s, about the static white noise of
# 0.29 deg/s per sample) to a strong one (1.5 deg/s), noise factors 1.3 to 3, edges
# abrupt, ramped over 0.5 s or over 2 s. Short bursts punish a window that stays long.
name: training_seed_gyro_short_bursts
description: TRAINING ONLY - Table 3 gyro, four short bursts (8-20 s), 100 Hz, 600 s
sample_rate_hz: 100
duration_s: 600
seed: 5101
flicker: exact
axes:
  - name: x
    noise:
      N: 1.72 deg/sqrt(h)
      B: 18.89 deg/h
      K: 102.28 deg/h/sqrt(h)
timeline:
  - type: burst
    start_s: 25
    duration_s: 8
    frequency_hz: 55
    amplitude: 0.6 deg/s
    ramp_s: 0
    noise:
      N: {factor: 1.5}
  - type: burst
    start_s: 150
    duration_s: 20
    frequency_hz: 45
    amplitude: 1.5 deg/s
    ramp_s: 0.5
    noise:
      N: {factor: 3}
      B: {factor: 2}
  - type: burst
    start_s: 330
    duration_s: 14
    frequency_hz: 80
    amplitude: 0.8 deg/s
    ramp_s: 2
    noise:
      N: {factor: 2.5}
      B: {factor: 1.5}
      K: {factor: 1.5}
  - type: burst
    start_s: 480
    duration_s: 12
    frequency_hz: 30
    amplitude: 0.4 deg/s
    ramp_s: 0
    noise:
      N: {factor: 1.3}
