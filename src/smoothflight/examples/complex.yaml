# §7.3 (Fig. 16): a complex trajectory with several hover points and large speed transitions,
# 0 -> 4 -> 0 m/s between hovers, ending in a hover over the start and a landing. Every hover's
# neighbours fly at 4 m/s, so a smooth (Catmull-Rom) speed schedule is flat at the hovers.
name: complex
waypoints:                      # x north, y east, alt up (m); v (m/s); hover (s)
  - {x: 0, y: 0, alt: 0, v: 0}
  - {x: 0, y: 0, alt: 10, v: 0, hover: 5}
  - {x: 40, y: 0, alt: 10, v: 4}
  - {x: 80, y: 0, alt: 10, v: 0, hover: 5}
  - {x: 100, y: 30, alt: 10, v: 4}
  - {x: 80, y: 60, alt: 10, v: 4}
  - {x: 40, y: 70, alt: 10, v: 0, hover: 5}
  - {x: 20, y: 40, alt: 10, v: 4}
  - {x: 0, y: 60, alt: 10, v: 0, hover: 5}
  - {x: -20, y: 30, alt: 10, v: 4}
  - {x: 0, y: 0, alt: 10, v: 0, hover: 5}
  - {x: 0, y: 0, alt: 0, v: 0}
