# A small catalog of machine mounts for `eli-vib tune --catalog`, in the
# form makers' tables give them: static stiffness along the mount's own
# axes [N/m], damping (a ratio for elastomer, viscous N s/m for a spring
# mount with a damper) and the rated load range along its own z [N].
#   eli-vib tune configs/machine-on-mounts.yaml --limits configs/limits-machine.yaml \
#     --catalog configs/mounts-catalog.yaml
# The numbers are representative, not one maker's: their orders follow the
# published tables of elastomer cone and bushing mounts (rated 1-10 kN at
# 3-8 mm static deflection, so kz = rated load / deflection ~ 3e5-2e6 N/m;
# shear (x, y) stiffness a quarter to a half of kz; damping ratio 0.04-0.08,
# a loss factor of 0.08-0.15 in natural rubber, more in butyl) and of steel
# spring mounts (20-30 mm deflection, kx ~ kz, ~0.5 % damping unless a
# viscous damper is fitted). A mount is used between its min and max load:
# below the min it is too stiff for its load (little isolation), above the
# max it creeps and wears.
mounts:
  - name: EC-250
    note: elastomer cone mount, natural rubber, 45 Sh A
    stiffness: {x: 1.6e5, y: 1.6e5, z: 6.0e5}
    damping_ratio: 0.05
    load_rating: {min: 1000, max: 2500}
  - name: EC-500
    note: elastomer cone mount, natural rubber, 55 Sh A
    stiffness: {x: 3.0e5, y: 3.0e5, z: 1.1e6}
    damping_ratio: 0.05
    load_rating: {min: 2000, max: 5000}
  - name: EC-800
    note: elastomer cone mount, natural rubber, 65 Sh A
    stiffness: {x: 5.0e5, y: 5.0e5, z: 1.8e6}
    damping_ratio: 0.06
    load_rating: {min: 3500, max: 8000}
  - name: EB-600
    note: bonded elastomer bushing mount, butyl (more damping, stiffer in shear)
    stiffness: {x: 5.5e5, y: 5.5e5, z: 1.3e6}
    damping_ratio: 0.08
    load_rating: {min: 2500, max: 6000}
  - name: SD-400
    note: steel spring mount with a viscous damper, 25 mm deflection at max load
    stiffness: {x: 1.4e5, y: 1.4e5, z: 1.6e5}
    damping: {x: 1500, y: 1500, z: 2000}
    load_rating: {min: 1500, max: 4000}
