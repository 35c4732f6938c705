# A fault on a rotor the vehicle does not have (rotor 5) on line 6: the loader must name file,
# line, key and value.
name: bad_fault
duration_s: 1.0
faults:
  - {type: rotor_failure, rotor: 5, t_s: 0.5}
