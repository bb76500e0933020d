# A 2.4 m x 1.2 m optical table on four pneumatic isolators with three
# levelling valves (the usual arrangement: two isolators on their own valve,
# the other two slaved on one). Illustrative numbers of the Newport/TMC class,
# not a catalogue entry.
#
# The slaved pair (valve C) is on a long side: sharing their air, the two
# resist no pitch (phi_y) about their centre, which the 1.9 m spaced iso-A and
# iso-B then carry alone. Slaved on a short side instead, they would leave the
# roll (phi_x), already the softest rocking, to two isolators 0.8 m apart.
#
#   eli-vib modal configs/optical-table-air.yaml
#
# The isolators are described by their air, not by a stiffness: each one's
# vertical stiffness follows from its pressure (the load over its effective
# area), its volume and the polytropic exponent; the two isolators on valve C
# share their air, so together they resist no roll about their own centre
# (docs/air-springs.md).
name: Optical table on air isolators
body:
  # 700 kg table (2.4 m x 1.2 m x 0.3 m honeycomb) and 300 kg of optics spread
  # over it: the radii of gyration of the solid box.
  mass: 1000.0
  radii_of_gyration: {x: 0.357, y: 0.698, z: 0.775}
supports:
  # Load points: the tops of the isolators, 0.25 m under the centre of mass
  # (the table's underside), 0.25 m in from the ends and 0.2 m from the sides.
  - name: iso-A
    position: [0.95, 0.40, -0.25]
    air: {area: 8.0e-3, volume: 2.0e-3, polytropic: 1.4, pendulum_length: 0.18}
    damping: {x: 150, y: 150, z: 430}   # laminar flow to the reservoir, ~10 %
    levelling: A
    load_rating: {min: 450, max: 4500}
  - name: iso-B
    position: [-0.95, 0.40, -0.25]
    air: {area: 8.0e-3, volume: 2.0e-3, polytropic: 1.4, pendulum_length: 0.18}
    damping: {x: 150, y: 150, z: 430}
    levelling: B
    load_rating: {min: 450, max: 4500}
  - name: iso-C1
    position: [0.95, -0.40, -0.25]
    air: {area: 8.0e-3, volume: 2.0e-3, polytropic: 1.4, pendulum_length: 0.18}
    damping: {x: 150, y: 150, z: 430}
    levelling: C
    load_rating: {min: 450, max: 4500}
  - name: iso-C2
    position: [-0.95, -0.40, -0.25]
    air: {area: 8.0e-3, volume: 2.0e-3, polytropic: 1.4, pendulum_length: 0.18}
    damping: {x: 150, y: 150, z: 430}
    levelling: C
    load_rating: {min: 450, max: 4500}
valves: [A, B, C]
points:
  interferometer: [0.80, 0.30, 0.15]   # 0.1 m above the table top
  laser: [-0.70, -0.25, 0.20]
