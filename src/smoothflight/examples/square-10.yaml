# §7.2: a 10 m square, speeds 0, 1, 2, 1 m/s at the vertices, back to a hover at the
# start, then landing.
name: square-10
waypoints:                      # x north, y east, alt up (m); v (m/s); hover (s)
  - {x: 0, y: 0, alt: 0, v: 0}
  - {x: 0, y: 0, alt: 10, v: 0, hover: 5}
  - {x: 10, y: 0, alt: 10, v: 1}
  - {x: 10, y: 10, alt: 10, v: 2}
  - {x: 0, y: 10, alt: 10, v: 1}
  - {x: 0, y: 0, alt: 10, v: 0, hover: 5}
  - {x: 0, y: 0, alt: 0, v: 0}
