# an area in the wrong units by 300 orders of magnitude
body: {mass: 900, radii_of_gyration: {x: 0.5, y: 0.7, z: 0.8}}
supports:
  - {position: [0.6, 0.45, -0.25], air: {area: 1e-300, volume: 2.1e-3}, levelling: A}
  - {position: [0.6, -0.45, -0.25], air: {area: 7.9e-3, volume: 2.1e-3}, levelling: B}
  - {position: [-0.6, 0.45, -0.25], air: {area: 7.9e-3, volume: 2.1e-3}, levelling: C}
  - {position: [-0.6, -0.45, -0.25], air: {area: 7.9e-3, volume: 2.1e-3}, levelling: C}
