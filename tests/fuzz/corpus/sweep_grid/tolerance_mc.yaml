# Monte Carlo tolerance study of the default upshift: 40 cases, each key drawn
# independently; case i's values come from a generator seeded by (seed, i),
# so they do not depend on threads, ranks or the other cases.
monte_carlo:
  count: 40
  seed: 2024
  parameters:
    clutch.mu_c: {dist: normal, mean: 0.30, sd: 0.015}          # friction coefficient, -
    gearbox.kgS: {dist: normal, mean: 0.15, sd: 0.01}           # N·m/N
    actuator.bvp: {dist: lognormal, mu: 8.41183, sigma: 0.1}   # N·s/m, median e^mu = 4500
    actuator.restitution: {dist: uniform, min: 0.1, max: 0.3}   # -
