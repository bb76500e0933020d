# Limits that the example platform (configs/eli-np-platform.yaml) fails:
# a stiffer bounce target, a 1.5 Hz machine too close to the bounce mode,
# tighter static deflection, a VC-E optics criterion and short isolator travel.
#   eli-vib check configs/eli-np-platform.yaml --limits configs/limits-fail.yaml
limits:
  frequency_hz: {min: 0.8, max: 3.0}
  modes:
    - {label: Z, min: 2.0}
  avoid:
    - {name: vacuum pump, frequency_hz: 1.5, margin: 0.1}
  separation: {min_ratio: 1.05}
  static: {max_deflection: 0.03, no_tension: true}
  response:
    - point: laser_head
      ground: {curve: VC-A}
      criterion: VC-E
  seismic:
    stroke: {max: 0.10}        # isolators with 100 mm of travel are too short
