base: hover.yaml
random: {count: 3, method: normal, axes: [{key: drone.airframe.mass_kg, mean: 0.9, std: 0.05}]}
