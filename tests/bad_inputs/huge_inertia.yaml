body: {mass: 100, radii_of_gyration: {x: 1e200, y: 1e200, z: 1e200}}
supports: {symmetric: {a: 1, b: 1, h: 0.5, stiffness: {x: 1e5, y: 1e5, z: 1e5}}}
