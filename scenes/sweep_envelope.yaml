# The emulation envelope: where the testbed emulates a free body faithfully, over what a target
# can be (mass, inertia, tumble rate and axis, drift) and how it is struck (pad stiffness).
# probe_offset's strike (5 cm above the centre of mass, 0.1 m/s) on a target released at 6 s,
# emulated and ideal (mode both): the verdict of each trial says whether the emulation was
# faithful and, if not, which tolerance or which limit of the vehicle it crossed. Map it with
#   zerog plot DIR --axes target.mass_kg,target.angular_velocity_deg_s --metric fidelity.faithful
name: sweep_envelope
base: probe_offset.yaml
mode: both
set: ["duration_s=12.5"]   # the strike (first contact at ~10.9 s) and 1.6 s after it
seed: 11
grid:
  - {key: target.mass_kg, values: [0.45, 0.9, 1.8]}
  # the shipped target, and one elongated about x (long axis: small moment)
  - {key: target.inertia_kg_m2, values: [[4.0e-3, 6.0e-3, 8.0e-3], [2.0e-3, 9.0e-3, 9.0e-3]]}
  # at rest, 5 deg/s about no principal axis, 20 deg/s about the vertical, 20 deg/s about x
  - {key: target.angular_velocity_deg_s, values: [[0, 0, 0], [4.0, 2.6, 1.5], [0, 0, 20], [20, 0, 0]]}
  - {key: target.velocity_m_s, values: [[0, 0, 0], [0.05, 0, 0]]}
  - {key: contact.stiffness_N_m, values: [1.0e3, 1.0e4]}
