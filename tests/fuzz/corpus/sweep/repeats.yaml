base: probe_impact.yaml
mode: ideal
repeats: 3
set: ["duration_s=2"]
