# The 120 s drive cycle of drive_cycle_120s.yaml (12 shifts 1-2-3-4-5-6-5-4-3-2-1-2-3,
# same road load) driven by shift requests: the built-in shift controller
# (README "Controllers in the loop") does every shift; T_e is the driver's demand,
# the open-loop table without the rows that shaped each shift.
name: drive_cycle_120s_closed_loop
description: "Soak: 120 s, 12 shifts 1-2-3-4-5-6-5-4-3-2-1-2-3 by shift requests, amt_shift in the loop"
duration: 120
output_dt: 0.01            # s: keeps the 120 s trace small
initial:
  engine_speed_rpm: 3000
  gear: 1
  clutch: locked
  steady: true
inputs:
  T_e: [[0, 250], [6.5, 250], [7.5, 200], [8, 200], [9.6, 300], [14.5, 300], [15.5, 200],
      [16, 200], [17.6, 300], [23.5, 300], [24.5, 200], [25, 200], [26.6, 300],
      [32.5, 300], [33.5, 200], [34, 200], [35.6, 300], [41.5, 300], [42.5, 200],
      [43, 200], [44.6, 100], [50.5, 100], [51.5, 50], [52, 50], [53.6, 50],
      [59.5, 50], [60.5, 50], [61, 50], [62.6, 50], [68.5, 50], [69.5, 50], [70, 50],
      [71.6, 50], [77.5, 50], [78.5, 50], [79, 50], [80.6, 50], [86.5, 50], [87.5, 50],
      [88, 50], [89.6, 150], [90.5, 150], [91.5, 200], [92, 200], [93.6, 250],
      [100.5, 250], [101.5, 200], [102, 200], [103.6, 150]]
  T_w: [[0, 20], [6.5, 20], [7.5, 20], [8.6, 20], [9.6, 20], [14.5, 20], [15.5, 20],
      [16.6, 20], [17.6, 20], [23.5, 20], [24.5, 20], [25.6, 20], [26.6, 20],
      [32.5, 20], [33.5, 20], [34.6, 20], [35.6, 20], [41.5, 20], [42.5, 20],
      [43.6, 20], [44.6, 200], [50.5, 200], [51.5, 20], [52.6, 20], [53.6, 650],
      [59.5, 650], [60.5, 20], [61.6, 20], [62.6, 650], [68.5, 650], [69.5, 20],
      [70.6, 20], [71.6, 650], [77.5, 650], [78.5, 20], [79.6, 20], [80.6, 650],
      [86.5, 650], [87.5, 20], [88.6, 20], [89.6, 20], [90.5, 20], [91.5, 20],
      [92.6, 20], [93.6, 20], [100.5, 20], [101.5, 20], [102.6, 20], [103.6, 20]]
controller:
  type: amt_shift
  period: 1.0e-3
  shifts: [[8.01, 2], [16.01, 3], [25.01, 4], [34.01, 5], [43.01, 6], [52.01, 5], [61.01, 4],
      [70.01, 3], [79.01, 2], [88.01, 1], [92.01, 2], [102.01, 3]]
checks:
  - name: twelve shifts (4 automaton transitions each)
    count: {subsystem: gearbox}
    range: [48, 48]
  - name: ends in third gear
    final: gear_state
    equals: Engaged3
  - name: ends with the clutch locked
    final: clutch_state
    equals: locked
