/** @file
GaussianSource: seeded standard normal draws, the same on every platform — the
sensor model's noise (control/Sensors.h, studies/SensorModel.h) and the
parameter draws of `synth --perturb`. */
#pragma once

#include <cstdint>
#include <random>

namespace amt {

/** Standard normal draws from std::mt19937_64 with Box–Muller written out
(the engine's sequence is fixed by the C++ standard; std::normal_distribution's
is not, so the transformation stays here and every platform draws the same). */
class GaussianSource {
public:
    explicit GaussianSource(std::uint64_t seed);
    double uniform();  ///< in [0, 1)
    double normal();   ///< N(0, 1)

private:
    std::mt19937_64 engine_;
    bool spare_ = false;
    double spareValue_ = 0;
};

/** A seed for draw `index` of stream `seed` (splitmix64 of both): a source
seeded by it gives the same draws whatever came before, so a draw that must
not depend on history (a sampled controller's sensor noise, replayed after an
integrator restart) needs no generator state kept. */
std::uint64_t streamSeed(std::uint64_t seed, std::uint64_t index);

}  // namespace amt
