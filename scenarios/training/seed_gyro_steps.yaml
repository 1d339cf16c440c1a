# TRAINING ONLY: one of the records `gyronoise tune-pid` tunes the PID-DAVAR gains on
# (docs/pid-tuning.md). It must differ from every scored scenario (scenarios/*.yaml):
# gains tuned on the record they are scored on would be scored on their own noise.
#
# The seed paper's gyro (its Table 3) whose noise changes WITHOUT a vibration: an abrupt
# step of N to 2.2 times its value at 150 s (a lasting change, no sinusoid: the window
# must follow a change the burst's sinusoid does not announce), a ramp back to 1.2 times
# over 40 s from 330 s, and one 25 s burst at 42 Hz, 0.7 deg/s, in between.
name: training_seed_gyro_steps
description: TRAINING ONLY - Table 3 gyro, a step and a ramp in N and one burst, 100 Hz, 600 s
sample_rate_hz: 100
duration_s: 600
seed: 5103
flicker: exact
axes:
  - name: x
    noise:
      N: 1.72 deg/sqrt(h)
      B: 18.89 deg/h
      K: 102.28 deg/h/sqrt(h)
timeline:
  - type: step
    time_s: 150
    noise:
      N: {factor: 2.2}
  - type: burst
    start_s: 240
    duration_s: 25
    frequency_hz: 42
    amplitude: 0.7 deg/s
    ramp_s: 1
    noise:
      N: {factor: 1.5}
  - type: ramp
    start_s: 330
    duration_s: 40
    noise:
      N: 2.064 deg/sqrt(h)
