# A tactical-grade gyro (the class of navigation IMUs for guided vehicles): values
# typical of the class, not of one part: N = 0.1 deg/sqrt(h), B = 0.8 deg/h,
# K = 1 deg/h/sqrt(h). The ADEV falls as N/sqrt(tau) to a floor of 0.664 B = 0.53 deg/h
# near tau = 130 s and rises again past about an hour.
# Such units output integrated delta-angles with a finite LSB: quantizer_step is a real
# quantizer of the integrated angle (step D = 0.1 arcsec). The white angle noise per
# sample, N * sqrt(1/fs) = 0.42 arcsec, is about 4 D, so the quantizer dithers itself
# and acts as quantization noise Q = D / sqrt(12) (docs/theory.md s.2).
# 200 Hz, 2 h (1,440,000 samples).
name: tactical_grade
description: tactical-grade gyro with a delta-angle quantizer, 200 Hz, 2 h
sample_rate_hz: 200
duration_s: 7200
seed: 102
flicker: exact
axes:
  - name: x
    noise:
      N: 0.1 deg/sqrt(h)
      B: 0.8 deg/h
      K: 1 deg/h/sqrt(h)
    quantizer_step: 0.1 arcsec
