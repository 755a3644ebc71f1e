# §7.2: 12 points on a circle of radius 30 m centred on the origin, speeds rising from 0 to
# 3.5 m/s in 0.5 m/s steps and falling again, closing the loop in a hover at the start, then landing.
# Coordinates are r cos(30° k), r sin(30° k), rounded to 1e-12 m.
name: circle-30
waypoints:                      # x north, y east, alt up (m); v (m/s); hover (s)
  - {x: 30, y: 0, alt: 0, v: 0}
  - {x: 30, y: 0, alt: 10, v: 0, hover: 5}
  - {x: 25.980762113533, y: 15, alt: 10, v: 0.5}
  - {x: 15, y: 25.980762113533, alt: 10, v: 1}
  - {x: 0, y: 30, alt: 10, v: 1.5}
  - {x: -15, y: 25.980762113533, alt: 10, v: 2}
  - {x: -25.980762113533, y: 15, alt: 10, v: 2.5}
  - {x: -30, y: 0, alt: 10, v: 3}
  - {x: -25.980762113533, y: -15, alt: 10, v: 3.5}
  - {x: -15, y: -25.980762113533, alt: 10, v: 3}
  - {x: 0, y: -30, alt: 10, v: 2.5}
  - {x: 15, y: -25.980762113533, alt: 10, v: 2}
  - {x: 25.980762113533, y: -15, alt: 10, v: 1.5}
  - {x: 30, y: 0, alt: 10, v: 0, hover: 5}
  - {x: 30, y: 0, alt: 0, v: 0}
