# A 2.4 t machine (e.g. a compressor skid) on five inclined elastomer mounts.
# The centre of mass is offset from the mount pattern and the body has
# products of inertia, so all six rigid-body modes couple.
name: Machine on inclined mounts
body:
  mass: 2400.0
  inertia:                       # about the centre of mass [kg m^2]
    xx: 820.0
    yy: 1540.0
    zz: 1790.0
    xy: -65.0                    # tensor convention: J_xy = -integral(x y dm)
    xz: 110.0
    yz: 24.0
supports:
  - name: front-left
    position: [0.95, 0.60, -0.45]
    stiffness: {x: 3.5e5, y: 3.5e5, z: 1.4e6}
    damping: {x: 800, y: 800, z: 2500}
    orientation: [0, -30, 0]     # tilted 30 deg about y, leaning inwards
  - name: front-right
    position: [0.95, -0.60, -0.45]
    stiffness: {x: 3.5e5, y: 3.5e5, z: 1.4e6}
    damping: {x: 800, y: 800, z: 2500}
    orientation: [0, -30, 0]
  - name: rear-left
    position: [-1.10, 0.55, -0.50]
    stiffness: {x: 3.0e5, y: 3.0e5, z: 1.2e6}
    damping: {x: 700, y: 700, z: 2200}
    orientation: [0, 30, 0]
  - name: rear-right
    position: [-1.10, -0.55, -0.50]
    stiffness: {x: 3.0e5, y: 3.0e5, z: 1.2e6}
    damping: {x: 700, y: 700, z: 2200}
    orientation: [0, 30, 0]
  - name: centre
    position: [-0.05, 0.0, -0.48]
    stiffness: {x: 2.0e5, y: 2.0e5, z: 9.0e5}
    rotational_stiffness: {x: 0, y: 0, z: 500}
    damping: {x: 500, y: 500, z: 1600}
points:
  motor_bearing: [0.7, 0.2, 0.35]
  control_panel: [-1.2, 0.5, 0.6]
