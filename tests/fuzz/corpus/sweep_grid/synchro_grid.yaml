# Full-factorial grid over the synchroniser gain and the piston damping of the
# default 1st -> 2nd upshift (amtsim sweep --grid examples/sweeps/synchro_grid.yaml
# --out out/synchro_grid): 3 x 3 = 9 cases, the first key varying slowest.
# kgS sets the cone torque per newton of fork force (synchronisation time);
# bvp limits the piston's speed across neutral (MODEL.md §4.3).
grid:
  gearbox.kgS: [0.10, 0.15, 0.20]                  # N·m/N
  actuator.bvp: {from: 3500, to: 5500, steps: 3}   # N·s/m
