body:
  mass: 1000.0
  inertia: {xx: 100, yy: 100, zz: 500}
supports:
  symmetric: {a: 1.0, b: 0.8, h: 0.3, stiffness: {x: 1.0e5, y: 1.0e5, z: 4.0e5}}
