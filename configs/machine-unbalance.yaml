# A 5 t machine (a fan or pump set) on six mounts, its rotor turning at up to
# 1500 rpm (25 Hz). The rotor is balanced to ISO 21940-11 grade G6.3: its
# unbalance U = m G / omega_max pulls on the bearings with a force U omega^2
# that turns with the shaft. `eli-vib sweep` of this file runs up over the
# speed range; `eli-vib sweep --at-rpm 1500` gives the response at speed.
name: Fan set on six mounts
body:
  mass: 5000.0
  inertia: {xx: 1900.0, yy: 3600.0, zz: 4300.0}   # about the centre of mass [kg m^2]
supports:
  - {name: m1, position: [1.2, 0.65, -0.55], stiffness: {x: 1.2e6, y: 1.2e6, z: 3.0e6}, damping: {x: 2500, y: 2500, z: 6000}}
  - {name: m2, position: [0.0, 0.65, -0.55], stiffness: {x: 1.2e6, y: 1.2e6, z: 3.0e6}, damping: {x: 2500, y: 2500, z: 6000}}
  - {name: m3, position: [-1.2, 0.65, -0.55], stiffness: {x: 1.2e6, y: 1.2e6, z: 3.0e6}, damping: {x: 2500, y: 2500, z: 6000}}
  - {name: m4, position: [1.2, -0.65, -0.55], stiffness: {x: 1.2e6, y: 1.2e6, z: 3.0e6}, damping: {x: 2500, y: 2500, z: 6000}}
  - {name: m5, position: [0.0, -0.65, -0.55], stiffness: {x: 1.2e6, y: 1.2e6, z: 3.0e6}, damping: {x: 2500, y: 2500, z: 6000}}
  - {name: m6, position: [-1.2, -0.65, -0.55], stiffness: {x: 1.2e6, y: 1.2e6, z: 3.0e6}, damping: {x: 2500, y: 2500, z: 6000}}
points:
  fan_bearing: [0.9, 0.0, 0.45]
excitations:
  # the shaft along x, turning counter-clockwise seen from +x (y towards z)
  - {kind: unbalance, balance_grade: G6.3, rotor_mass: 800, axis: x, direction: ccw,
     at: fan_bearing, speed_rpm: [300, 1500]}
