# Limits for the machine on mounts (configs/machine-on-mounts.yaml): its
# modes between 3 and 12 Hz, clear of the 24.5 Hz compressor, apart from one
# another, and a small static sag on mounts that stay in compression.
#   eli-vib check configs/machine-on-mounts.yaml --limits configs/limits-machine.yaml
limits:
  frequency_hz: {min: 3.0, max: 12.0}
  avoid:
    - {name: compressor, frequency_hz: 24.5, margin: 0.3}
  separation: {min_ratio: 1.02}
  static: {max_deflection: 0.01, no_tension: true}
