body: {mass: 1000.0
