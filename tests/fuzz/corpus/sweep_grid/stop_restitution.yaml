# Stop study on the default upshift: the Newton restitution of the gearbox
# actuator's six rigid contacts (MODEL.md §4.3), 0 (plastic) to 0.6, against
# the impact count, peak impact speed and impulse and the shift metrics.
grid:
  actuator.restitution: {from: 0.0, to: 0.6, steps: 7}   # -
