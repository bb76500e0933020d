# A platform whose texts are HTML: the report must show them escaped (no
# script, no tag, nothing fetched). Used by tests/test_fuzz.py.
name: "<script>alert('name')</script> & <b>bold</b>"
body:
  mass: 1000.0
  radii_of_gyration: {x: 0.5, y: 0.7, z: 0.8}
supports:
  - name: "<img src=http://x.example/a.png>"
    position: [0.6, 0.4, -0.2]
    stiffness: {x: 2.0e4, y: 2.0e4, z: 5.0e4}
    damping: {x: 100, y: 100, z: 300}
  - name: "</td><fuzz-b>"
    position: [-0.6, 0.4, -0.2]
    stiffness: {x: 2.0e4, y: 2.0e4, z: 5.0e4}
    damping: {x: 100, y: 100, z: 300}
  - name: "a&amp;b"
    position: [-0.6, -0.4, -0.2]
    stiffness: {x: 2.0e4, y: 2.0e4, z: 5.0e4}
    damping: {x: 100, y: 100, z: 300}
  - name: "<!--"
    position: [0.6, -0.4, -0.2]
    stiffness: {x: 2.0e4, y: 2.0e4, z: 5.0e4}
    damping: {x: 100, y: 100, z: 300}
points:
  "<svg onload=alert(1)>": [0.1, 0.1, 0.3]
limits:
  frequency_hz: {min: 0.5, max: 30}
  response:
    - point: "<svg onload=alert(1)>"
      ground: {curve: VC-A, axes: [z]}
      criterion: VC-C
