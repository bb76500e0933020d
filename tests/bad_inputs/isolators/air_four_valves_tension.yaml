# Four valves: the elastic split puts a pull on the rear (the CM is in front of all four).
body: {mass: 900, radii_of_gyration: {x: 0.5, y: 0.7, z: 0.8}}
supports:
  - {name: iso-1, position: [-0.1, 0.45, -0.25], air: {area: 7.9e-3, volume: 2.1e-3}, stiffness: {x: 1e4, y: 1e4}}
  - {name: iso-2, position: [-0.1, -0.45, -0.25], air: {area: 7.9e-3, volume: 2.1e-3}, stiffness: {x: 1e4, y: 1e4}}
  - {name: iso-3, position: [-1.2, 0.45, -0.25], air: {area: 7.9e-3, volume: 2.1e-3}, stiffness: {x: 1e4, y: 1e4}}
  - {name: iso-4, position: [-1.6, -0.45, -0.25], air: {area: 7.9e-3, volume: 2.1e-3}, stiffness: {x: 1e4, y: 1e4}}
