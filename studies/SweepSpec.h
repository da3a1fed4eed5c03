/** @file
SweepSpec: the grid file of `amtsim sweep` (docs/sweep.md) — which parameters
vary and how, expanded into numbered cases.

A full-factorial grid: every combination of the listed values, the first key
varying slowest (case ids 0 … N−1 in that nested-loop order):

    grid:
      drivetrain.kcg: [2800, 3200, 3600]                  # a list of values
      clutch.mu_c: {from: 0.27, to: 0.33, steps: 4}       # evenly spaced, ends included
      actuator.stop_stiffness: {from: 1.0e6, to: 1.0e9, steps: 4, scale: log}
      solver.integrator: [cpodes, rkmerson]               # a name-valued key: a list

A Monte Carlo study: `count` cases, each key drawn independently from its
distribution; case i draws from its own generator seeded by (seed, i), so a
case's values do not depend on which others run, on threads or on ranks:

    monte_carlo:
      count: 200
      seed: 1
      parameters:
        clutch.mu_c: {dist: normal, mean: 0.30, sd: 0.01}
        actuator.restitution: {dist: uniform, min: 0.0, max: 0.5}
        oil.beta: {dist: lognormal, mu: 20.2, sigma: 0.1}   # ln(x) ~ N(mu, sigma²)

Keys are the parameter registry's `section.symbol` (model/Parameters.h; only
numbers and names, not tables or vectors). Each listed or range value is
checked against the key's own rule when the file is read (an error names the
file, line and key); sampled values and the cross-field rules are checked per
case, and a case that breaks one is recorded as failed. */
#pragma once

#include "core/InputError.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace amt {

/** Deterministic random numbers of one Monte Carlo case: xoshiro256** seeded
by SplitMix64 from (seed, case id), normals by Box–Muller — the same values
on every platform and thread. */
class SweepRng {
public:
    SweepRng(std::uint64_t seed, std::uint64_t caseId);
    std::uint64_t next();
    /// Uniform in [0, 1) with 53 random bits.
    double uniform();
    /// Standard normal N(0, 1).
    double normal();

private:
    std::uint64_t s_[4];
};

/** One distribution of a Monte Carlo key. */
struct SweepDistribution {
    enum class Kind { Normal, Uniform, LogNormal };
    Kind kind = Kind::Normal;
    double a = 0;  ///< normal: mean; uniform: min; lognormal: mu (of ln x)
    double b = 0;  ///< normal: sd; uniform: max; lognormal: sigma (of ln x)

    double sample(SweepRng& rng) const;
    double mean() const;      ///< exact mean of the distribution
    double variance() const;  ///< exact variance
    /// "normal" | "uniform" | "lognormal"
    const char* kindName() const;
};

/** One varied key: a list of values (grid) or a distribution (Monte Carlo). */
struct SweepAxis {
    std::string key;                        ///< `section.symbol`
    int line = 0;                           ///< line in the grid file
    bool numeric = true;                    ///< false for name-valued keys (solver.integrator)
    bool logScale = false;                  ///< a range with `scale: log` (plotted on a log axis)
    std::vector<std::string> values;        ///< grid: the values as --set text (numbers exact)
    std::optional<SweepDistribution> dist;  ///< Monte Carlo
};

/** A parsed grid file. */
struct SweepSpec {
    enum class Kind { Grid, MonteCarlo };
    Kind kind = Kind::Grid;
    std::vector<SweepAxis> axes;
    std::size_t count = 0;   ///< Monte Carlo sample count
    std::uint64_t seed = 0;  ///< Monte Carlo seed
    std::string origin;      ///< file path or label, for messages

    /// @throws InputError (file:line: key: rule) for a missing file or any invalid content
    static SweepSpec loadFile(const std::string& path);
    static SweepSpec loadString(const std::string& text, const std::string& origin);

    std::size_t numCases() const;
    std::vector<std::string> keys() const;
    /** The value of each axis for case `id` (0-based), as --set text: the
    listed value, or the sample formatted to read back exactly.
    @throws std::out_of_range for id >= numCases() */
    std::vector<std::string> caseValues(std::size_t id) const;
    /** A canonical text of the whole spec (kind, keys, values or distribution
    parameters, count, seed): equal texts expand to equal cases. */
    std::string canonical() const;
    /// "grid" | "monte_carlo"
    const char* kindName() const { return kind == Kind::Grid ? "grid" : "monte_carlo"; }
};

}  // namespace amt
