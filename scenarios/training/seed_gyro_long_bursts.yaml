# TRAINING ONLY: one of the records `gyronoise tune-pid` tunes the PID-DAVAR gains on
# (docs/pid-tuning.md). It must differ from every scored scenario (scenarios/*.yaml):
# gains tuned on the record they are scored on would be scored on their own noise.
#
# The seed paper's gyro (its Table 3) with LONG bursts (35 s to 60 s) and one very short
# strong knock (5 s at 2 deg/s), at times and frequencies the paper's shaker never used
# (52, 75 and 38 Hz; 75 Hz aliases to 25 Hz at 100 Hz), amplitudes 0.5 to 2 deg/s, noise
# factors 1.5 to 2.5. Long quiet stretches between them reward a window that grows back.
name: training_seed_gyro_long_bursts
description: TRAINING ONLY - Table 3 gyro, long bursts (35-60 s) and a 5 s knock, 100 Hz, 600 s
sample_rate_hz: 100
duration_s: 600
seed: 5102
flicker: exact
axes:
  - name: x
    noise:
      N: 1.72 deg/sqrt(h)
      B: 18.89 deg/h
      K: 102.28 deg/h/sqrt(h)
timeline:
  - type: burst
    start_s: 60
    duration_s: 60
    frequency_hz: 52
    amplitude: 0.5 deg/s
    ramp_s: 1.5
    noise:
      N: {factor: 1.5}
      B: {factor: 1.5}
  - type: burst
    start_s: 305
    duration_s: 5
    frequency_hz: 75
    amplitude: 2 deg/s
    ramp_s: 0
    noise:
      N: {factor: 2.5}
  - type: burst
    start_s: 400
    duration_s: 35
    frequency_hz: 38
    amplitude: 1.2 deg/s
    ramp_s: 1
    noise:
      N: {factor: 2}
      B: {factor: 2}
      K: {factor: 2}
