# Motion capture drops out for 0.3 s at t = 4 s in hover (occluded markers): the controller
# flies on the last position and velocity it had. Expected: ridden out, recovered.
extends: hover.yaml
name: fault_sensor_dropout
duration_s: 7.0
script:
  - {t_s: 0.0, label: take-off, mode: position, position_m: [0.0, 0.0, 1.0], position_move_s: 2.0}
faults:
  - {type: sensor_dropout, sensor: mocap, t_s: 4.0, duration_s: 0.3}
