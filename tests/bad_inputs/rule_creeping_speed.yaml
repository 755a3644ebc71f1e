# 0 < v <= v_eps: §5 treats it as a stop, validation as moving
name: base
waypoints:                      # x north, y east, alt up (m); v (m/s); hover (s)
  - {x: 0, y: 0, alt: 0, v: 0}
  - {x: 0, y: 0, alt: 10, v: 0, hover: 2}
  - {x: 30, y: 0, alt: 10, v: 0.005}
  - {x: 30, y: 30, alt: 10, v: 0, hover: 2}
  - {x: 30, y: 30, alt: 0, v: 0}
