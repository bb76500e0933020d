body: {mass: 800, radii_of_gyration: {x: 0.5, y: 0.6, z: 0.7}}
supports:
  symmetric: {a: 0.6, b: 0.4, h: 0.2, stiffness: {x: 1.0e4, y: 1.0e4, z: 5.0e4}}
limits:
  frequency_hz: {min: 0.1}
  support_load:
    - {min: 3000, max: 1000}
