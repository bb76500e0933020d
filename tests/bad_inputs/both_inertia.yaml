body:
  mass: 1000.0
  radii_of_gyration: {x: 1.0, y: 1.5, z: 1.6}
  inertia: {xx: 1000, yy: 2250, zz: 2560}
supports:
  symmetric: {a: 1.0, b: 0.8, h: 0.3, stiffness: {x: 1.0e5, y: 1.0e5, z: 4.0e5}}
