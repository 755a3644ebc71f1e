# Take off, hover 30 s at 10 m, land: the vertical segments only.
name: hover
waypoints:                      # x north, y east, alt up (m); v (m/s); hover (s)
  - {x: 0, y: 0, alt: 0, v: 0}
  - {x: 0, y: 0, alt: 10, v: 0, hover: 30}
  - {x: 0, y: 0, alt: 0, v: 0}
