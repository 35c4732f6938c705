drone: {airframe: {mass_kg: -1}}
