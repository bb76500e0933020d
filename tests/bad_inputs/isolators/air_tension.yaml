# Three valves, but the centre of mass lies outside their triangle: the
# rear group would have to pull (negative gauge pressure).
body: {mass: 800, radii_of_gyration: {x: 0.5, y: 0.6, z: 0.7}}
supports:
  - {name: f1, position: [1.0, 0.4, -0.2], air: {area: 7.9e-3, volume: 2.1e-3}, levelling: A}
  - {name: f2, position: [1.0, -0.4, -0.2], air: {area: 7.9e-3, volume: 2.1e-3}, levelling: B}
  - {name: r1, position: [0.5, 0.4, -0.2], air: {area: 7.9e-3, volume: 2.1e-3}, levelling: C}
  - {name: r2, position: [0.5, -0.4, -0.2], air: {area: 7.9e-3, volume: 2.1e-3}, levelling: C}
