# §7.1 baseline: takeoff, a short hover, then a straight 100 m leg north at 5 m/s.
# One speed change only (0 -> v on the first leg); the flight ends airborne at speed (End state).
name: line-5
waypoints:                      # x north, y east, alt up (m); v (m/s); hover (s)
  - {x: 0, y: 0, alt: 0, v: 0}
  - {x: 0, y: 0, alt: 10, v: 0, hover: 5}
  - {x: 20, y: 0, alt: 10, v: 5}
  - {x: 40, y: 0, alt: 10, v: 5}
  - {x: 60, y: 0, alt: 10, v: 5}
  - {x: 80, y: 0, alt: 10, v: 5}
  - {x: 100, y: 0, alt: 10, v: 5}
