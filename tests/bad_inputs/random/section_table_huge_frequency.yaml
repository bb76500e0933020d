name: random corpus
body:
  mass: 1000.0
  radii_of_gyration: {x: 0.5, y: 0.7, z: 0.8}
supports:
  symmetric:
    a: 0.6
    b: 0.4
    h: 0.2
    stiffness: {x: 2.0e4, y: 2.0e4, z: 5.0e4}
    damping: {x: 100, y: 100, z: 300}
points:
  top: [0.1, 0.1, 0.3]
random:
  inputs:
    - {axis: X, psd: {table: [[1, 1e-6], [1e300, 1e-6]], units: g2/Hz}}
