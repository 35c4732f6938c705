# The force/torque sensor between ring and cage drifts by a constant 0.1 N at t = 6.5 s, after
# the release of the weightless target at rest (capture_static, before the arm reaches it). The
# bias sits below the sensor's 0.15 N deadband, so the virtual body feels no phantom push.
# Expected: ridden out (phantom velocity 0). Raise force_N above the deadband to see it fail.
extends: capture_static.yaml
name: fault_ft_bias
duration_s: 10.0
faults:
  - {type: ft_bias, t_s: 6.5, force_N: [0.1, 0.0, 0.0]}
