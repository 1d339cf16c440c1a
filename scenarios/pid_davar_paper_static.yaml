# The seed paper's reference gyro, static (no vibration).
# Source: Zhang et al., "PID-DAVAR", Micromachines 2023, 14, 792, Table 3 ("Reference
# Value", the Allan analysis of the MGZ211HC MEMS gyro at rest): N = 1.72 deg/sqrt(h),
# B = 18.89 deg/h, K = 102.28 deg/h^1.5. Sampled as in its section 5: 100 Hz, 600 s
# (60,000 samples). The paper analyses the gyro's Z axis; a single-axis scenario calls
# its axis x, so the CSV column is rate_x_rad_s.
# Note (docs/theory.md s.5): with these values the ADEV has no flat floor; its minimum,
# about 19 deg/h near tau = 105 s, is where the N and K asymptotes cross, so a 600 s
# record cannot separate B from K. See pid_davar_paper_static_2h.yaml for a longer one.
name: pid_davar_paper_static
description: PID-DAVAR paper (Micromachines 2023) Table 3 reference gyro, static, 100 Hz, 600 s
sample_rate_hz: 100
duration_s: 600
seed: 20230792
flicker: exact
axes:
  - name: x
    noise:
      N: 1.72 deg/sqrt(h)
      B: 18.89 deg/h
      K: 102.28 deg/h/sqrt(h)
