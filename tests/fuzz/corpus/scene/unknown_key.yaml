# A scene with a misspelt key (mas_kg) on line 6: the loader must name file, line and key.
name: bad
duration_s: 1.0
drone:
  airframe:
    mas_kg: 0.9
