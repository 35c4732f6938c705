physics: {dt_s: 0.003}
