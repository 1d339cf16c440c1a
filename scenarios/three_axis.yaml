# A three-axis consumer IMU on one board, with a scripted timeline; it exercises every
# part of the schema (see scenarios/README.md):
#  * three axes with slightly different coefficients, correlated at 0.3 (the noise of
#    each term is shared in part between axes on one die);
#  * an always-on 12 Hz vibration (a cooling fan) of 0.02 deg/s on every axis;
#  * a 25 Hz burst on x and y, 300-420 s, with N three times higher during it, and the
#    Gauss-Markov drift twice as large, ramped over 2 s;
#  * a step of B on z at 900 s to an absolute 15 deg/h, spread over 60 s;
#  * a ramp of N on every axis by a factor 1.3 from 1200 s to 1500 s.
# The streaming flicker generator is used (bank of Gauss-Markov processes; about 1 %
# ripple, see docs/theory.md s.2).
# 100 Hz, 30 min.
name: three_axis
description: three-axis consumer IMU with a burst, a step and a ramp, 100 Hz, 30 min
sample_rate_hz: 100
duration_s: 1800
seed: 105
flicker: streaming
axis_correlation: 0.3
axes:
  - name: x
    noise:
      N: 0.30 deg/sqrt(h)
      B: 8 deg/h
      K: 20 deg/h/sqrt(h)
    gauss_markov: {sigma: 2 deg/h, correlation_time_s: 60}
    bias: 0.2 deg/s
    vibration:
      - {frequency_hz: 12, amplitude: 0.02 deg/s, phase_rad: 0}
  - name: y
    noise:
      N: 0.32 deg/sqrt(h)
      B: 9 deg/h
      K: 22 deg/h/sqrt(h)
    gauss_markov: {sigma: 2 deg/h, correlation_time_s: 60}
    bias: -0.1 deg/s
    vibration:
      - {frequency_hz: 12, amplitude: 0.02 deg/s, phase_rad: 1.2}
  - name: z
    noise:
      N: {value: 0.35, unit: deg/sqrt(h)}
      B: {value: 10, unit: deg/h}
      K: {value: 25, unit: deg/h/sqrt(h)}
    gauss_markov: {sigma: 2 deg/h, correlation_time_s: 60}
    bias: 0.05 deg/s
    vibration:
      - {frequency_hz: 12, amplitude: 0.02 deg/s, phase_rad: 2.4}
timeline:
  - type: burst
    start_s: 300
    duration_s: 120
    frequency_hz: 25
    amplitude: 0.5 deg/s
    ramp_s: 2
    axes: [x, y]
    noise:
      N: {factor: 3}
      gauss_markov_sigma: {factor: 2}
  - type: step
    time_s: 900
    ramp_s: 60
    axes: [z]
    noise:
      B: 15 deg/h
  - type: ramp
    start_s: 1200
    duration_s: 300
    noise:
      N: {factor: 1.3}
