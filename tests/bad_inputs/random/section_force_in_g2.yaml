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
    - force: z
      at: top
      psd: {table: [[10, 25.0], [100, 25.0]], units: g2/Hz}
