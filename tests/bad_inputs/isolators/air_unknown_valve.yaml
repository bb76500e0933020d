body: {mass: 800, radii_of_gyration: {x: 0.5, y: 0.6, z: 0.7}}
valves: [A, B, C]
supports:
  - name: f1
    position: [0.6, 0.4, -0.2]
    air: {area: 7.9e-3, volume: 2.1e-3}
    levelling: A
  - name: f2
    position: [0.6, -0.4, -0.2]
    air: {area: 7.9e-3, volume: 2.1e-3}
    levelling: B
  - name: r1
    position: [-0.6, 0.4, -0.2]
    levelling: D
    air: {area: 7.9e-3, volume: 2.1e-3}
  - name: r2
    position: [-0.6, -0.4, -0.2]
    air: {area: 7.9e-3, volume: 2.1e-3}
    levelling: C
