# The climb loop on rotor speed (smoothflight.control, FLY_ON_ROTOR_SPEED): flown when the onboard
# monitor finds the collective servo stuck (docs/faults.md). The collective stays where the servo
# is and the climb-rate error drives the governor's command Ω_c; at a fixed collective the thrust
# goes with Ω², so a lower Ω descends. Kept apart from gains.yaml, which control/design.py
# regenerates whole. Units: rad/s of Ω_c per m/s of climb, times in s.
#
# Model (hover linearisation, plant.trim.linearise, governor off): heave ċ = Z_w c + K_Ω ΔΩ with
# Z_w = -0.8132 1/s and K_Ω = 0.11702 m/s² per rad/s (2 g / Ω_nom = 0.11749 for T ∝ Ω²); the rotor
# Ω̇ = -1.363 ΔΩ + 63.55 δ_t, closed by the gov loop of gains.yaml (Kp 0.02, Ti 0.5 s) to
# s² + 2.634 s + 2.542 (ω_n 1.59 rad/s, ζ 0.83): the governor, not the heave, limits this loop.
# Gains: with that model and the alt loop's Kp of 0.8 (landing) and 1.0 (hover) around it, Kp = 5,
# Ti = 4 s put the slowest closed-loop pole at -0.37 rad/s and every pole at ζ ≥ 0.64 (a grid over
# Kp, Ti: faster choices lose damping; derivative action on the climb rate gains nothing).
gains:
  kp: 5.0
  ti_s: 4.0
  td_s: 0.0
  kd: 10.0
limits:
  u_min: 133.6    # 0.8 Ω_nom: the tail rotor (geared to the main rotor) keeps 64 % of its thrust
  u_max: 175.35   # 1.05 Ω_nom: an overspeed margin; power ∝ Ω³ at fixed pitch, 1.25 kW of 2 kW
  tt_s: 2.0       # Ti / 2, control/design.py's tracking time for a PI loop
# The heave model's inverse for the reference climb c_ref: ΔΩ_ff = (ċ_ref − Z_w c_ref) / K_Ω.
per_climb_radps_per_mps: 6.948930207269275         # −Z_w / K_Ω
per_climb_accel_radps_per_mps2: 8.545580312361077  # 1 / K_Ω
# The FSM's largest vertical acceleration in a safe landing (braking 1 m/s², descent ramp 0.5 m/s²):
# a larger change of v_fsm in one tick is a step of the reference, not an acceleration to follow.
climb_accel_ff_max_mps2: 0.5
