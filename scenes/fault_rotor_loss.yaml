# Rotor 2 (front-left) loses 30 % of its thrust at t = 3 s while the vehicle hovers at 1 m: the
# rate loop's integrators and the mixer take up the roll, pitch and yaw imbalance, and the
# altitude integral (on by default) the lost lift. Expected: recovered. Without the
# integral the paper's PD alone sags about 18 cm: --set control.position.ki_z_1_s3=0.
extends: hover.yaml
name: fault_rotor_loss
duration_s: 10.0
script:
  - {t_s: 0.0, label: take-off, mode: position, position_m: [0.0, 0.0, 1.0], position_move_s: 2.0}
faults:
  - {type: rotor_loss, rotor: 2, t_s: 3.0, thrust_fraction: 0.7}
