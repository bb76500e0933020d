body:
  mass: 0
  radii_of_gyration: {x: 1.0, y: 1.5, z: 1.6}
supports:
  symmetric: {a: 1.0, b: 0.8, h: 0.3, stiffness: {x: 1.0e5, y: 1.0e5, z: 4.0e5}}
