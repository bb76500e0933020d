# Limits that the example platform (configs/eli-np-platform.yaml) meets.
#   eli-vib check configs/eli-np-platform.yaml --limits configs/limits-pass.yaml
limits:
  frequency_hz: {min: 0.8, max: 3.0}      # a spring-isolated slab: 1-3 Hz
  modes:
    - {label: Z, min: 1.2, max: 2.0}      # bounce
  avoid:
    - {name: cooling pump, frequency_hz: 24.5, margin: 0.2}
    - {name: mains-driven fans, frequency_hz: 50.0, margin: 0.1}
  separation: {min_ratio: 1.003}
  decoupling: {min_energy: 0.8}
  static: {max_deflection: 0.12, no_tension: true}
  response:
    - point: laser_head
      ground: {spectrum: ground-site.csv}      # measured site spectrum (x, y, z)
      criterion: VC-C                          # the optics table allows VC-C
    - point: operator_floor
      excitation: {force: Fz, amplitude: 2000, frequency_hz: 24.5, at: gamma_source}
      human: {weighting: Wk, max_aw: 0.315}    # ISO 2631-1: not uncomfortable
  support_force:                               # what the pump puts into the floor
    - {max: 500.0, band: [20.0, 30.0], excitation: {force: Fz, amplitude: 2000, at: gamma_source}}
  seismic:                                     # the platform's seismic: case (P100)
    stroke: {max: 0.20}                        # isolator travel [m]
    acceleration: {at: laser_head, max_g: 1.0}
