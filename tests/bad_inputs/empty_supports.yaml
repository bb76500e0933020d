body:
  mass: 1000.0
  radii_of_gyration: {x: 1.0, y: 1.5, z: 1.6}
supports: []
