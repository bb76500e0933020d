body: {mass: 800, radii_of_gyration: {x: 0.5, y: 0.6, z: 0.7}}
supports:
  - position: [0.6, 0.4, -0.2]
    stiffness: {x: 1.0e4, y: 1.0e4, z: 5.0e4}
    dynamic:
      z: [[1, 1.2, 0.1], [10, 0, 0.1]]
  - {position: [0.6, -0.4, -0.2], stiffness: {x: 1.0e4, y: 1.0e4, z: 5.0e4}}
  - {position: [-0.6, 0.4, -0.2], stiffness: {x: 1.0e4, y: 1.0e4, z: 5.0e4}}
  - {position: [-0.6, -0.4, -0.2], stiffness: {x: 1.0e4, y: 1.0e4, z: 5.0e4}}
