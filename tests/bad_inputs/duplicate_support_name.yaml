body:
  mass: 1000.0
  radii_of_gyration: {x: 1.0, y: 1.5, z: 1.6}
supports:
  - name: corner
    position: [1.0, 0.75, -0.4]
    stiffness: {x: 2.0e5, y: 2.0e5, z: 8.0e5}
  - name: corner
    position: [-1.0, 0.75, -0.4]
    stiffness: {x: 2.0e5, y: 2.0e5, z: 8.0e5}
