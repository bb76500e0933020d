# Three valves whose centres lie on the x axis: nothing levels the roll.
body: {mass: 900, radii_of_gyration: {x: 0.5, y: 0.7, z: 0.8}}
supports:
  - {position: [0.6, 0.0, -0.25], air: {area: 7.9e-3, volume: 2.1e-3}, levelling: A}
  - {position: [-0.6, 0.0, -0.25], air: {area: 7.9e-3, volume: 2.1e-3}, levelling: B}
  - {position: [0.0, 0.45, -0.25], air: {area: 7.9e-3, volume: 2.1e-3}, levelling: C}
  - {position: [0.0, -0.45, -0.25], air: {area: 7.9e-3, volume: 2.1e-3}, levelling: C}
