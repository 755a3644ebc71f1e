# The catalogue of bad inputs (docs/robustness.md): every file here must be refused by every
# command listed (default: plan, render, convert and fly) with exit code 2 and one line on stderr
#   smoothflight COMMAND: error: FILE: ITEM: RULE...
# and no output file. `item: null` marks a rule about the whole file (no item to name).
# `rule` is a substring of RULE. `convert` is left out where the rule is about flight, not form.
# Checked by tests/test_bad_inputs.py; see docs/robustness.md.
- file: empty.yaml
  item: null
  rule: file is empty
  why: no bytes at all
- file: whitespace_only.json
  item: null
  rule: file is empty
  why: blanks and tabs only
- file: utf16_bom.yaml
  item: null
  rule: 'not UTF-8 text (byte 0: 0xff)'
  why: UTF-16 with its byte-order mark FF FE
- file: utf16le_no_bom.csv
  item: null
  rule: contains NUL bytes
  why: 'UTF-16-LE without BOM: every ASCII letter is followed by a NUL'
- file: latin1_name.yaml
  item: null
  rule: 'not UTF-8 text (byte 7: 0xfc)'
  why: '''Zürich'' in Latin-1: ü is the lone byte 0xFC'
- file: nul_byte.yaml
  item: null
  rule: contains NUL bytes
  why: a NUL byte inside waypoint 3
- file: yaml_truncated.yaml
  item: line 7
  rule: 'not valid YAML: did not find expected '','' or ''}'''
  why: cut inside a flow mapping
- file: yaml_tab_indent.yaml
  item: line 5
  rule: 'not valid YAML: tabs are not allowed in YAML; use spaces'
  why: tab indentation
- file: yaml_duplicate_key.yaml
  item: line 6
  rule: 'not valid YAML: duplicate key ''v'''
  why: v twice in one waypoint
- file: yaml_duplicate_top_key.yaml
  item: line 6
  rule: 'not valid YAML: duplicate key ''waypoints'''
  why: two waypoint lists
- file: yaml_python_tag.yaml
  item: line 2
  rule: 'not valid YAML: could not determine a constructor for the tag'
  why: '!!python/object/apply: the safe loader builds plain data only'
- file: yaml_alias_bomb.yaml
  item: name
  rule: '''name'' must be a non-empty string, got [[[...]'
  why: billion laughs; the message shows a bounded repr
- file: yaml_not_a_mapping.yaml
  item: document
  rule: the document must be a mapping with a 'waypoints' list
  why: a bare list
- file: yaml_scalar_document.yaml
  item: document
  rule: the document must be a mapping with a 'waypoints' list
  why: one string
- file: yaml_unknown_top_key.yaml
  item: document
  rule: unknown key 'max_sped'
  why: typo of max_speed
- file: yaml_unknown_waypoint_key.yaml
  item: waypoint 3
  rule: 'unknown key ''speed'' (known: x, y, alt, v, hover)'
  why: speed for v
- file: yaml_missing_key.yaml
  item: waypoint 3
  rule: missing 'v'
  why: no speed
- file: yaml_waypoints_mapping.yaml
  item: waypoints
  rule: '''waypoints'' must be a list of waypoint mappings'
  why: one mapping
- file: yaml_waypoint_list.yaml
  item: waypoint 2
  rule: must be a mapping with keys x, y, alt, v, got [0, 0, 10, 0]
  why: a list
- file: yaml_name_number.yaml
  item: name
  rule: '''name'' must be a non-empty string, got 42'
  why: a number as name
- file: yaml_alt_string.yaml
  item: waypoint 3
  rule: '''alt'' must be a number, got ''ten'''
  why: a word
- file: yaml_v_bool.yaml
  item: waypoint 3
  rule: '''v'' must be a number, got True'
  why: YAML 1.1 'yes' is a boolean
- file: yaml_x_date.yaml
  item: waypoint 3
  rule: '''x'' must be a number, got datetime.date(2024, 1, 1)'
  why: YAML date
- file: yaml_nan.yaml
  item: waypoint 3
  rule: '''alt'' must be finite, got nan'
  why: '.nan'
- file: yaml_NaN.yaml
  item: waypoint 3
  rule: '''x'' must be finite, got nan'
  why: '.NaN'
- file: yaml_inf.yaml
  item: waypoint 3
  rule: '''v'' must be finite, got inf'
  why: '.inf'
- file: yaml_neg_Inf.yaml
  item: waypoint 3
  rule: '''y'' must be finite, got -inf'
  why: '-.Inf'
- file: yaml_1e400.yaml
  item: waypoint 3
  rule: '''hover'' must be finite, got inf'
  why: 1.0e400 overflows to inf
- file: yaml_huge_int.yaml
  item: waypoint 3
  rule: '''x'' must be finite, got an integer too large for a float'
  why: 10^400
- file: yaml_speed_1e308.yaml
  item: waypoint 3
  rule: speed 1e+308 m/s is above the maximum 10.0 m/s
  why: finite, absurd speed
- file: yaml_x_1e308.yaml
  item: waypoint 3
  rule: '''x'' 1e+308 m is beyond ±1e+07 m of the local origin'
  why: finite, absurd position
- file: yaml_setting_nan.yaml
  item: settings
  rule: '''max_speed'' must be finite, got nan'
  why: .NAN in a setting
- file: settings_max_speed_above_envelope.yaml
  item: settings
  rule: '''max_speed'' 20.0 m/s is above the 14.5 m/s the autopilot''s gains are designed up to'
  why: beyond the fastest level trim the forward gains are designed at
- file: settings_negative_max_speed.yaml
  item: settings
  rule: '''max_speed'' must be positive, got -1.0'
  why: negative limit
- file: settings_reserve_over_endurance.yaml
  item: settings
  rule: '''reserve'' (200.0 s) must be below ''endurance'' (100.0 s)'
  why: reserve above endurance
- file: settings_takeoff_above_max.yaml
  item: settings
  rule: '''takeoff_speed'' 4.0 m/s is above ''max_speed'' 3.0 m/s'
  why: climb too fast
- file: settings_zero_lateral_accel.yaml
  item: settings
  rule: '''max_lateral_accel'' must be positive, got 0.0'
  why: no turn possible
- file: home_lat_91.yaml
  item: home
  rule: '''lat'' must be within [-90, 90] degrees, got 91.0'
  why: latitude out of range
- file: home_missing_lon.yaml
  item: home
  rule: missing 'lon'
  why: no longitude
- file: rule_one_waypoint.yaml
  item: waypoints
  rule: a flight needs at least 2 waypoints
  why: ground start only
- file: rule_start_in_air.yaml
  item: waypoint 1
  rule: the first waypoint is the ground start and needs alt 0, got 5.0
  why: airborne start
- file: rule_takeoff_not_vertical.yaml
  item: waypoint 2
  rule: the takeoff is vertical
  why: top of takeoff 5 m off
- file: rule_takeoff_with_speed.yaml
  item: waypoint 2
  rule: the takeoff ends in a hover
  why: top of takeoff at 1 m/s
- file: rule_negative_speed.yaml
  item: waypoint 3
  rule: speed v must not be negative, got -2.0
  why: v < 0
- file: rule_creeping_speed.yaml
  item: waypoint 3
  rule: speed v = 0.005 m/s is neither 0 (a stop) nor above v_ε = 0.01 m/s
  why: 0 < v ≤ v_ε, a speed §5 treats as zero
- file: rule_negative_hover.yaml
  item: waypoint 3
  rule: hover time must not be negative, got -1.0
  why: hover < 0
- file: rule_hover_with_speed.yaml
  item: waypoint 3
  rule: a hover time needs speed v = 0
  why: hover on a moving waypoint
- file: rule_speed_above_max.yaml
  item: waypoint 3
  rule: speed 12.0 m/s is above the maximum 10.0 m/s
  why: above the limit
- file: rule_below_ground.yaml
  item: waypoint 3
  rule: altitude -5.0 m is below the ground (alt 0)
  why: alt -5
- file: rule_ground_mid_flight.yaml
  item: waypoint 3
  rule: only the last waypoint may be on the ground
  why: touch down mid-flight
- file: rule_landing_not_vertical.yaml
  item: waypoint 5
  rule: the landing is vertical
  why: touchdown 10 m off
- file: rule_repeated_position.yaml
  item: waypoint 4
  rule: 'same position as waypoint 3: a segment needs length'
  why: zero-length leg
- file: rule_start_moving.yaml
  item: waypoint 1
  rule: the ground start needs v 0 and no hover time
  why: v 1 on the ground
- file: rule_landing_with_hover.yaml
  item: waypoint 5
  rule: the landing waypoint needs v 0 and no hover time
  why: hover at touchdown
- file: rule_two_stops.yaml
  item: waypoint 3
  rule: two successive zero-speed flight waypoints
  why: §5 forbids stop after stop
- file: fly_short_leg_turn.yaml
  item: waypoint 3
  rule: 'leg too short to turn: turning 90.0° at 5 m/s'
  why: R = 25/2 = 12.5 m > 10 m leg
  commands: &id001
  - plan
  - render
  - fly
- file: fly_reversal.yaml
  item: waypoint 3
  rule: 'leg too short to turn: turning 180.0° at 1 m/s'
  why: a U-turn at speed
  commands: *id001
- file: fly_endurance_hover.yaml
  item: waypoint 2
  rule: the endurance runs out here
  why: 2000 s hover > 1680 s
- file: fly_endurance_plan.yaml
  item: waypoint 7
  rule: exceeds the endurance 1800 s less the reserve 120 s
  why: Eq. 4 time of 200 m legs at 1 m/s passes 1680 s on the way to waypoint 7
  commands: *id001
- file: fly_speed_schedule_overshoot.yaml
  item: waypoint 4
  rule: the speed schedule peaks at 11.249 m/s
  why: Catmull-Rom speeds through 0, 10, 10, 0 overshoot the 10 m/s limit
  commands: *id001
  args:
  - --speed
  - catmull-rom
- file: fly_velocity_jump.yaml
  item: waypoint 2
  rule: the reference velocity jumps by 10 m/s here, more than the 7.74 m/s the autopilot follows
  why: a step speed schedule leaves the hover at 10 m/s; the vehicle would fall 10.9 m behind
  commands: *id001
  args:
  - --speed
  - step
- file: fly_climb_rate.yaml
  item: waypoint 3
  rule: the reference climbs or descends at up to 3.16 m/s on the way here, more than the 2.5 m/s
  why: 100 m up over a 316 m leg at up to 10 m/s
  commands: *id001
- file: json_truncated.json
  item: line 1
  rule: 'not valid JSON: Unterminated string'
  why: cut inside a key
- file: json_NaN_literal.json
  item: waypoint 3
  rule: '''alt'' must be finite, got nan'
  why: NaN literal (not JSON)
- file: json_Infinity_literal.json
  item: waypoint 3
  rule: '''y'' must be finite, got -inf'
  why: -Infinity literal (not JSON)
- file: json_1e400.json
  item: waypoint 3
  rule: '''v'' must be finite, got inf'
  why: 1e400 overflows
- file: json_duplicate_key.json
  item: null
  rule: 'not valid JSON: duplicate key ''v'''
  why: json reports no position for a duplicate
- file: json_string_number.json
  item: waypoint 3
  rule: '''v'' must be a number, got ''2'''
  why: quoted number
- file: json_null.json
  item: waypoint 3
  rule: '''alt'' must be a number, got None'
  why: 'null'
- file: json_top_array.json
  item: document
  rule: the document must be a mapping with a 'waypoints' list
  why: an array
- file: json_5000_digits.json
  item: waypoint 3
  rule: '''x'' must be finite, got inf'
  why: an integer beyond Python's 4300-digit limit
- file: csv_bad_header.csv
  item: line 1
  rule: the header must be exactly 'x,y,alt,v,hover', got 'x,y,z,v,hover'
  why: z for alt
- file: csv_short_row.csv
  item: waypoint 3 (line 4)
  rule: needs 5 fields, got 4
  why: no hover column
- file: csv_nan.csv
  item: waypoint 3 (line 4)
  rule: '''alt'' must be finite, got ''nan'''
  why: nan
- file: csv_NaN.csv
  item: waypoint 3 (line 4)
  rule: '''x'' must be finite, got ''NaN'''
  why: NaN
- file: csv_inf.csv
  item: waypoint 3 (line 4)
  rule: '''v'' must be finite, got ''inf'''
  why: inf
- file: csv_1e999.csv
  item: waypoint 3 (line 4)
  rule: '''hover'' must be finite, got ''1e999'''
  why: 1e999 overflows
- file: csv_text_cell.csv
  item: waypoint 3 (line 4)
  rule: '''alt'' must be a number, got ''ten'''
  why: a word
- file: csv_underscore_digits.csv
  item: waypoint 3 (line 4)
  rule: '''alt'' must be a decimal number, got ''1_0'''
  why: Python's float() reads 1_0 as 10
- file: csv_huge_field.csv
  item: line 4
  rule: 'not valid CSV: field larger than field limit'
  why: a 200 kB cell
- file: csv_below_ground.csv
  item: waypoint 3 (line 4)
  rule: altitude -3.0 m is below the ground
  why: alt -3
- file: wpl_bad_header.txt
  item: line 1
  rule: the header must be 'QGC WPL 110', got 'QGC WPL 120'
  why: unknown version
- file: wpl_field_count.txt
  item: line 3
  rule: needs 12 fields, got 11
  why: no AUTOCONTINUE
- file: wpl_inf.txt
  item: line 3
  rule: PARAM7 (field 11) must be finite, got 'inf'
  why: inf altitude
- file: wpl_nan.txt
  item: line 4
  rule: PARAM1 (field 5) must be finite, got 'nan'
  why: nan hold time
- file: wpl_no_home.txt
  item: line 2
  rule: no home line (index 0) after the header
  why: header only
- file: wpl_index_sequence.txt
  item: line 4
  rule: INDEX 3 is out of sequence, expected 2
  why: index skips 2
- file: wpl_unknown_frame.txt
  item: item 2 (line 4)
  rule: unknown frame 15
  why: reserved MAV_FRAME
- file: wpl_below_ground.txt
  item: item 2 (line 4)
  rule: altitude -4.0 m is below the ground
  why: relative alt -4
- file: wpl_speed_above_max.txt
  item: item 3 (line 5)
  rule: speed 25.0 m/s is above the maximum 10.0 m/s
  why: DO_CHANGE_SPEED 25
- file: wpl_jump_forever.txt
  item: item 3 (line 5)
  rule: DO_JUMP repeat -1 repeats forever
  why: an endless loop
- file: plan_truncated.plan
  item: line 10
  rule: 'not valid JSON: Expecting value'
  why: cut after 200 bytes
- file: plan_version_2.plan
  item: document
  rule: 'unsupported plan version 2 (supported: 1)'
  why: file version 2
- file: plan_no_home.plan
  item: mission
  rule: missing 'plannedHomePosition'
  why: no home
- file: plan_params_short.plan
  item: item 2
  rule: '''params'' must be a list of 7 numbers or nulls'
  why: 6 params
- file: plan_NaN_param.plan
  item: item 2
  rule: param 5 must be a number or null, got nan
  why: NaN latitude literal
- file: plan_duplicate_key.plan
  item: null
  rule: 'not valid JSON: duplicate key ''command'''
  why: json reports no position
- file: plan_jump_id_twice.plan
  item: item 2
  rule: doJumpId 1 is used twice
  why: two items with jump id 1
- file: plan_takeoff_below_home.plan
  item: item 1
  rule: takeoff altitude must be above home, got -5.0 m
  why: climb to -5 m
- file: plan_no_takeoff.plan
  item: item 1
  rule: before any NAV_TAKEOFF
  why: no takeoff
- file: plan_terrain_frame.plan
  item: item 2
  rule: altitude above terrain needs a terrain model
  why: terrain frame
