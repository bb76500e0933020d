# A 2.4 t machine on five inclined rubber mounts whose stiffness and damping
# depend on frequency (the mounts of machine-on-mounts.yaml, with the
# manufacturer's dynamic-stiffness curve). `stiffness` is the STATIC
# stiffness; each `dynamic` row is [frequency Hz, dynamic-to-static ratio,
# loss factor], interpolated log-log and held at its ends beyond them.
#   eli-vib modal configs/machine-on-rubber.yaml   (each mode at its own frequency)
#   eli-vib sweep configs/machine-on-rubber.yaml --force Fz --at motor_bearing
# Illustrative numbers for a natural-rubber mount (ratio 1.2-1.6, loss
# 0.08-0.14 over 1-200 Hz), not a catalogue's.
name: Machine on rubber mounts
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
    orientation: [0, -30, 0]     # tilted 30 deg about y, leaning inwards
    dynamic: &rubber             # the same curve on every axis
      - [1.0, 1.20, 0.08]
      - [10.0, 1.32, 0.10]
      - [50.0, 1.45, 0.12]
      - [200.0, 1.60, 0.14]
  - name: front-right
    position: [0.95, -0.60, -0.45]
    stiffness: {x: 3.5e5, y: 3.5e5, z: 1.4e6}
    orientation: [0, -30, 0]
    dynamic: *rubber
  - name: rear-left
    position: [-1.10, 0.55, -0.50]
    stiffness: {x: 3.0e5, y: 3.0e5, z: 1.2e6}
    orientation: [0, 30, 0]
    dynamic: *rubber
  - name: rear-right
    position: [-1.10, -0.55, -0.50]
    stiffness: {x: 3.0e5, y: 3.0e5, z: 1.2e6}
    orientation: [0, 30, 0]
    dynamic: *rubber
  - name: centre
    position: [-0.05, 0.0, -0.48]
    stiffness: {x: 2.0e5, y: 2.0e5, z: 9.0e5}
    rotational_stiffness: {x: 0, y: 0, z: 500}
    # a stiffer compound along its axis, the lateral axes static
    dynamic: {z: [[1.0, 1.3, 0.12], [100.0, 1.9, 0.2]]}
points:
  motor_bearing: [0.7, 0.2, 0.35]
  control_panel: [-1.2, 0.5, 0.6]
