body: {mass: 100, radii_of_gyration: {x: 1, y: 1, z: 1}}
supports: {symmetric: {a: 1, b: 1, h: 0.5, stiffness: {x: 1e300, y: 1e300, z: 1e300}}}
