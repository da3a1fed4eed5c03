# Clutch actuator alone (model/ClutchActuator.h): the clutch pressure ramps
# 0 -> 4 MPa -> 0; the release bearing x_c1 and the plate lift x_c2 answer
# through the diaphragm spring, the lever and the plate springs.
model: clutch_actuator
name: clutch_stroke
description: "clutch actuator alone: p_cp 0 -> 4 MPa -> 0"
duration: 0.4
output_dt: 1.0e-3
inputs:
  p_cp: [[0, 0], [0.02, 0], [0.12, 4.0e6], [0.2, 4.0e6], [0.3, 0]]   # Pa
