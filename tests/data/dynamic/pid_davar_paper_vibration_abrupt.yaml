# The paper's vibration scenario (scenarios/pid_davar_paper_vibration.yaml) with abrupt
# edges (ramp_s: 0 on every burst): checks that the segmentation's ramp-refined
# intervals still cover steps (docs/dynamic-validation.md, "Edge intervals on ramped
# edges"). Written for this project; everything else as the shipped scenario.
# The seed paper's vibration experiment (Zhang et al., "PID-DAVAR", Micromachines 2023,
# 14, 792, section 5): the MGZ211HC MEMS gyro on a shaker, 100 Hz, 600 s; shaker bursts
# at 40 s for 30 s (60 Hz), at 230 s for 50 s (65 Hz) and at 460 s for 50 s (70 Hz).
# At 100 Hz the 60/65/70 Hz vibrations alias to 40/35/30 Hz (docs/theory.md s.2).
# Baseline: the paper's Table 3 reference gyro (as pid_davar_paper_static.yaml).
#
# ASSUMPTIONS (the paper gives no numbers for them; see scenarios/README.md):
#  * Vibration amplitude 1.0 deg/s at each burst. The static white noise of this gyro
#    is N * sqrt(fs) = 0.29 deg/s per sample, so a burst stands out of the signal
#    about as clearly as in the paper's Figure 4.
#  * Noise during a burst: N, B and K each twice their static value. The paper's
#    Figure 7 (DAVAR estimates of N, B, K against time) shows all three rising during
#    each burst and returning to the static level after it ("When the shaker stops
#    vibrating, all the noise terms of the gyroscope are restored to the previous
#    state", section 5); a common factor of 2 is our reading of that rise.
#  * Edges ramped over 1 s (shaker spin-up and run-down) rather than abrupt.
#  * The truth edges are the scripted ones (40/70, 230/280, 460/510 s). The paper's
#    Table 2 "mutation reference value" for the second burst, 237.3 / 286.3 s, is a
#    measured edge of its own record, not the shaker schedule.
name: pid_davar_paper_vibration_abrupt
description: PID-DAVAR paper vibration experiment (three shaker bursts), 100 Hz, 600 s
sample_rate_hz: 100
duration_s: 600
seed: 20230794
flicker: exact
axes:
  - name: x
    noise:
      N: 1.72 deg/sqrt(h)
      B: 18.89 deg/h
      K: 102.28 deg/h/sqrt(h)
timeline:
  - type: burst
    start_s: 40
    duration_s: 30
    frequency_hz: 60
    amplitude: 1.0 deg/s
    ramp_s: 0
    noise:
      N: {factor: 2}
      B: {factor: 2}
      K: {factor: 2}
  - type: burst
    start_s: 230
    duration_s: 50
    frequency_hz: 65
    amplitude: 1.0 deg/s
    ramp_s: 0
    noise:
      N: {factor: 2}
      B: {factor: 2}
      K: {factor: 2}
  - type: burst
    start_s: 460
    duration_s: 50
    frequency_hz: 70
    amplitude: 1.0 deg/s
    ramp_s: 0
    noise:
      N: {factor: 2}
      B: {factor: 2}
      K: {factor: 2}
