# A narrow 1,200 kg table with an enclosure on top: its centre of mass is
# 1 m above four supports only 0.6 m apart across. The roll stiffness of the
# vertical springs, 4 kz b^2 = 9,576 N m/rad, is below the overturning term
# of the weight, W h = 11,768 N m/rad: the table tips over (docs/gravity.md).
#
#   eli-vib check configs/tall-table.yaml
name: Narrow table with enclosure
body:
  mass: 1200.0
  inertia: {xx: 300.0, yy: 500.0, zz: 400.0}   # about the CM [kg m^2]
supports:
  symmetric:
    a: 0.9                                     # supports at x = +-0.9 m
    b: 0.3                                     # and y = +-0.3 m
    h: 1.0                                     # the CM 1 m above them
    stiffness: {x: 2.0e4, y: 2.0e4, z: 2.66e4} # each of the four [N/m]
limits:
  frequency_hz: {min: 0.3, max: 4.0}
