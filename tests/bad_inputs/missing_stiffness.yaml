body:
  mass: 1000.0
  radii_of_gyration: {x: 1.0, y: 1.5, z: 1.6}
supports:
  symmetric: {a: 1.0, b: 0.8, h: 0.3}
