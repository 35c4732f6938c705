# A contact experiment: how approach speed, pad stiffness and tumble rate change the capture
# and the fidelity of the emulation. 3 approach speeds x 3 stiffnesses x 3 tumble rates (0, 5 and
# 15 deg/s about the same non-principal axis), two seeds each: 54 trials of the tumbling
# capture, emulated and ideal side by side.
# Run: zerog batch scenes/sweep_contact.yaml --out runs/sweep_contact --jobs 2
name: sweep_contact
base: capture_tumble.yaml
mode: both
seed: 7
repeats: 2
grid:
  - {key: arm.approach_speed_m_s, values: [0.01, 0.02, 0.04]}
  - {key: contact.stiffness_N_m, range: {from: 1.0e3, to: 1.0e4, steps: 3, log: true}}
  - {key: target.angular_velocity_deg_s, values: [[0.0, 0.0, 0.0], [2.0, 2.5, 3.8], [6.0, 7.5, 11.4]]}
