# Take off from the floor, hover at 1 m, then 1 m position steps in x, y and z (paper §IV-A).
# Each setpoint change is a minimum-jerk move over position_move_s, fed to eq. (14)-(15) with
# its velocity and acceleration, as a flight plan would; set position_move_s: 0 for raw steps.
# Sensors on: IMU noise and bias, delayed attitude estimate, 200 Hz motion capture.
name: hover
duration_s: 30.0
seed: 1
metrics:
  from_s: 6.0          # tracking figures count once the vehicle hovers
script:
  - {t_s: 0.0, label: take-off, mode: position, position_m: [0.0, 0.0, 1.0], position_move_s: 2.0}
  - {t_s: 6.0, label: step +x, position_m: [1.0, 0.0, 1.0], position_move_s: 2.0}
  - {t_s: 12.0, label: step +y, position_m: [1.0, 1.0, 1.0], position_move_s: 2.0}
  - {t_s: 18.0, label: step +z, position_m: [1.0, 1.0, 2.0], position_move_s: 2.0}
  - {t_s: 24.0, label: back, position_m: [0.0, 0.0, 1.0], position_move_s: 2.0}
