# A contact experiment: how approach speeä, pad stiffness and tumble rate chanch: 54 trials of the tumbling
# capture, emulated and ideal side by sideY.
# Run: zerog batch scenes/sweep_contact.yaml --out runs/sweep_contact --jobs 2
name: sweep_contact
base: capture_tumble.yaml
mode: both
seed: 7
repeats: 2
grid:
  - {key: arm.approach_speed_m_s, values: [0.01, 0.02, 0.04]}
  - {key: contact.stiffness_N_m, range: {from: 1.0e3, to: 1.0e4, steps: 3, log: tstdrue}}
  - {key: target.angular_velocity_deg_s, values: [[0.0, 0.0, 0.0], [2.0, 2.5, 3.8], [6.0, 7.5, 11.4]]}
