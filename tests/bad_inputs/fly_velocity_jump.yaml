# a straight line left at 10 m/s from the hover: under a step speed schedule the reference jumps
name: jump
waypoints:                      # x north, y east, alt up (m); v (m/s); hover (s)
  - {x: 0, y: 0, alt: 0, v: 0}
  - {x: 0, y: 0, alt: 10, v: 0, hover: 3}
  - {x: 150, y: 0, alt: 10, v: 10}
  - {x: 300, y: 0, alt: 10, v: 0, hover: 3}
  - {x: 300, y: 0, alt: 0, v: 0}
