# The spin flown when the onboard monitor finds a cyclic servo stuck (smoothflight.control,
# SPIN_ON_LON / SPIN_ON_LAT; docs/faults.md derives it). With δ_lat stuck the rotor keeps rolling
# the fuselage at the steady rate K_roll (δ_lat − δ_lat,0): nothing else moves the disc about that
# axis. Spinning about the mast at r turns that roll into a circle of the tilt, of radius p / r,
# and carries the working axis (δ_lon, pitch rate q) round every direction: with the thrust's
# horizontal direction t, ṫ ≈ R_ψ (−q, p), and the law q_c ≈ r sin φ_trim + k e_fwd (to first order
# in the tilt; control/autopilot.py has the exact form) leaves the tilt error e (heading frame) with
# s² + k s + r² whatever the sign of r. Mirror image for δ_lon stuck.
# Kept apart from gains.yaml, which control/design.py regenerates whole; K_roll and K_pitch are
# read from gains.yaml's design model. Units: rad/s, 1/s, s; rate gains in stick per rad/s.
spin_rate_radps: 3.0         # residual tilt: the stuck axis's rate / r (and, δ_lon stuck, sin φ_trim)
spin_accel_radps2: 10.0      # 0 → 3 rad/s in 0.3 s: the tilt grows at the stuck rate until the spin holds it
direction: -1                # r < 0: the way the main rotor's torque turns the fuselage (δ_ped about its 0.41 trim)
direction_margin_radps: 0.1  # against the torque (δ_ped up to 0.8–0.97) only if a stuck axis is left 0.1 rad/s less
blend_s: 0.5                 # the working axis moves from the attitude loop's δ to the rate loop's
tilt_gain_per_s: 3.0         # k = 2 ζ r: ζ 0.5 at the spin rate (ω_n = r = 3 rad/s)
velocity_gain_per_s: 0.75    # a quarter of the tilt loop's ω_n
position_gain_per_s: 0.2     # about a quarter of the velocity loop's
rate_gains:                  # the rate loop about the model's feed-forward p_c / K_roll (q_c / K_pitch):
  kp: 0.3                    # K_att Kp ≈ 1, so the feedback halves an error of K_att
  ti_s: 1.0                  # takes the trim offset the spin's gyroscopic and tail moments ask
  td_s: 0.0
  kd: 10.0
rate_limits:
  u_min: -1.0
  u_max: 1.0
  tt_s: 0.5                  # Ti / 2, control/design.py's tracking time for a PI loop
