# The seed paper's reference gyro, static, over 2 h (720,000 samples at 100 Hz).
# Same coefficients as pid_davar_paper_static.yaml (the paper's Table 3 reference:
# N = 1.72 deg/sqrt(h), B = 18.89 deg/h, K = 102.28 deg/h^1.5). Two hours reach
# tau of about 1800 s (N/4 limit of the overlapping ADEV), where K dominates: the
# record length that K needs (docs/theory.md s.5).
name: pid_davar_paper_static_2h
description: PID-DAVAR paper Table 3 reference gyro, static, 100 Hz, 2 h
sample_rate_hz: 100
duration_s: 7200
seed: 20230793
flicker: exact
axes:
  - name: x
    noise:
      N: 1.72 deg/sqrt(h)
      B: 18.89 deg/h
      K: 102.28 deg/h/sqrt(h)
