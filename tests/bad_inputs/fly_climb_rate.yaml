# 100 m up over a 300 m leg at 10 m/s: the reference climbs at 3.16 m/s
name: climb
waypoints:                      # x north, y east, alt up (m); v (m/s); hover (s)
  - {x: 0, y: 0, alt: 0, v: 0}
  - {x: 0, y: 0, alt: 10, v: 0, hover: 3}
  - {x: 150, y: 0, alt: 60, v: 10}
  - {x: 300, y: 0, alt: 110, v: 0, hover: 3}
  - {x: 300, y: 0, alt: 0, v: 0}
