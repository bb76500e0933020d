body: {mass: 1e-300, radii_of_gyration: {x: 1, y: 1, z: 1}}
supports: {symmetric: {a: 1, b: 1, h: 0.5, stiffness: {x: 1e5, y: 1e5, z: 1e5}}}
