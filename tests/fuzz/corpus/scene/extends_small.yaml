extends: capture_static.yaml
duration_s: 2
target: {mass_kg: 1.2}
