# TRAINING ONLY: one of the records `gyronoise tune-pid` tunes the PID-DAVAR gains on
# (docs/pid-tuning.md). It must differ from every scored scenario (scenarios/*.yaml):
# gains tuned on the record they are scored on would be scored on their own noise.
#
# Another gyro grade, so that the gains do not fit one gyro's noise level only: the
# tactical-grade gyro of scenarios/tactical_grade.yaml (N 0.1 deg/sqrt(h), B 0.8 deg/h,
# K 1 deg/h/sqrt(h), 0.1 arcsec quantizer) at 200 Hz for 300 s (60,000 samples, the seed
# record's size), with three bursts. Its static white noise is N sqrt(fs) = 0.024 deg/s
# per sample, so the amplitudes (0.03 to 0.12 deg/s) stand out of it about as the
# paper's 1 deg/s bursts stand out of its gyro's 0.29 deg/s. 130 Hz aliases to 70 Hz.
name: training_tactical_bursts
description: TRAINING ONLY - tactical-grade gyro, three bursts, 200 Hz, 300 s
sample_rate_hz: 200
duration_s: 300
seed: 5104
flicker: exact
axes:
  - name: x
    noise:
      N: 0.1 deg/sqrt(h)
      B: 0.8 deg/h
      K: 1 deg/h/sqrt(h)
    quantizer_step: 0.1 arcsec
timeline:
  - type: burst
    start_s: 30
    duration_s: 15
    frequency_hz: 130
    amplitude: 0.05 deg/s
    ramp_s: 0.5
    noise:
      N: {factor: 2}
  - type: burst
    start_s: 120
    duration_s: 40
    frequency_hz: 63
    amplitude: 0.03 deg/s
    ramp_s: 1
    noise:
      N: {factor: 1.5}
      B: {factor: 2}
  - type: burst
    start_s: 225
    duration_s: 10
    frequency_hz: 24
    amplitude: 0.12 deg/s
    ramp_s: 0
    noise:
      N: {factor: 3}
