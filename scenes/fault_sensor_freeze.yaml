# The gyro and accelerometer freeze (a hung IMU driver repeating its last sample) for 0.5 s at
# t = 4 s in hover: the rate loop flies blind on a stuck body rate while the attitude estimate
# still moves, and its integrator winds up a growing roll/pitch oscillation. Expected: caught in
# time, recovered (about 2 cm off). Frozen for 1 s (--set faults.0.duration_s=1) the oscillation
# reaches 57° of roll and the vehicle falls to 0.35 m: not recovered by the end.
extends: hover.yaml
name: fault_sensor_freeze
duration_s: 7.0
script:
  - {t_s: 0.0, label: take-off, mode: position, position_m: [0.0, 0.0, 1.0], position_move_s: 2.0}
faults:
  - {type: sensor_freeze, sensor: imu, t_s: 4.0, duration_s: 0.5}
