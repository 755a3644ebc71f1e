# above the fastest speed the autopilot's gains are designed at
name: fast
max_speed: 20
waypoints:                      # x north, y east, alt up (m); v (m/s); hover (s)
  - {x: 0, y: 0, alt: 0, v: 0}
  - {x: 0, y: 0, alt: 10, v: 0, hover: 3}
  - {x: 150, y: 0, alt: 10, v: 5}
