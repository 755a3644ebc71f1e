# Sensor models of a typical small-UAV grade (docs/estimation.md gives the reasoning per value).
# Units are in the key names: _rad_s = rad/s, _per_rthz = per square-root hertz (noise density),
# _per_rts = per square-root second (random-walk intensity). Every rate must divide the IMU rate
# and the GPS latency must be a whole number of IMU periods, because the suite counts IMU ticks.
imu:
  rate_hz: 50.0                                 # one sample per control tick Ts = 0.02 s (the plant-input rate)
  gyro_noise_density_rad_s_per_rthz: 3.0e-4    # MEMS ~9e-5 (0.005 deg/s/rtHz) inflated x3 for rotor vibration
  gyro_bias_turn_on_rad_s: 0.01                # about 0.6 deg/s run-to-run bias
  gyro_bias_walk_rad_s_per_rts: 2.0e-5         # 1-sigma drift of about 0.04 deg/s after 1000 s
  accel_noise_density_m_s2_per_rthz: 4.0e-3    # ~400 ug/rtHz
  accel_bias_turn_on_m_s2: 0.05                # about 5 mg run-to-run bias
  accel_bias_walk_m_s2_per_rts: 2.0e-4
gps:
  rate_hz: 5.0
  latency_s: 0.1                               # fix time of validity to delivery
  position_noise_horizontal_m: 1.0
  position_noise_vertical_m: 2.0
  velocity_noise_horizontal_m_s: 0.1
  velocity_noise_vertical_m_s: 0.2
magnetometer:
  rate_hz: 10.0
  heading_noise_rad: 0.03                      # about 1.7 deg after tilt compensation
barometer:
  rate_hz: 25.0
  altitude_noise_m: 0.3
sonar:
  rate_hz: 10.0
  range_noise_m: 0.02
  range_min_m: 0.2
  range_max_m: 5.0
  max_tilt_rad: 0.35                           # beyond ~20 deg tilt the echo is lost
