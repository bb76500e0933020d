# ELI-NP-scale inertial platform on spring batteries (Magurele, Romania).
#
# ILLUSTRATIVE NUMBERS, NOT THE FACILITY'S DESIGN DATA. The real platform is a
# concrete slab of over 54,000 t on spring batteries and shock absorbers; no
# public source gives its dimensions, support count or target frequencies. This
# file models it as the support-vibrations paper does: a rigid body on four
# identical symmetric supports (each one standing for a group of springs), with
# values chosen to give the 1-3 Hz modes of a spring-isolated slab.
name: ELI-NP-scale platform (illustrative)
body:
  # An 80 m x 47 m x 6 m concrete slab at 2400 kg/m^3: 5.41e7 kg (54,100 t).
  mass: 5.41e7
  # A solid box: i_x^2 = (47^2 + 6^2)/12, i_y^2 = (80^2 + 6^2)/12,
  # i_z^2 = (80^2 + 47^2)/12.
  radii_of_gyration: {x: 13.68, y: 23.17, z: 26.77}
supports:
  symmetric:
    a: 35.0            # spring groups at x = +-35 m
    b: 20.0            # and y = +-20 m
    h: 3.0             # centre of mass 3 m above the spring plane
    # Each group: about 1/4 of the vertical stiffness that puts the bounce
    # mode near 1.6 Hz; horizontal stiffness ~0.6 of vertical, as for helical
    # steel springs.
    stiffness: {x: 8.0e8, y: 8.0e8, z: 1.37e9}
    # Viscous dampers: about 5 % of critical in bounce.
    damping: {x: 1.0e7, y: 1.0e7, z: 1.36e7}
points:
  laser_head: [12.0, -6.0, 4.5]      # on the top surface (z = +3 m) plus a 1.5 m bench
  gamma_source: [-25.0, 10.0, 4.0]
  operator_floor: [38.0, 22.0, 3.0]  # a corner of the top surface
# The design earthquake of the site: the Romanian code P100-1/2013 for
# Bucharest-Magurele (ag = 0.30 g for a 225-year mean return interval, control
# period TC = 1.6 s from the code's zonation maps; see docs/seismic.md).
#   eli-vib seismic configs/eli-np-platform.yaml
seismic:
  spectrum: {code: P100, ag: 0.30g, TC: 1.6}
  directions: [X, Y, Z]
  combination: CQC
  directional: SRSS
