// SPDX-License-Identifier: LGPL-2.1-or-later
// The particle-filter variant (paper section 6): 2-D particles over the displacement, each
// measured by the figure of merit, position = the merit-weighted expectation.
#pragma once

#include <cstdint>
#include <vector>

#include "colorhisttrack/search.h"
#include "colorhisttrack/tracker.h"

namespace cht
{

// A small, portable random stream (splitmix64): the same seed gives the same particles on
// every platform and standard library, unlike std::normal_distribution.
class Random
{
public:
    explicit Random(std::uint64_t seed)
        : state_(seed)
    {
    }
    std::uint64_t next();
    double uniform(); // [0, 1)
    double normal(); // mean 0, standard deviation 1 (Box-Muller)

private:
    std::uint64_t state_;
};

struct Particle {
    double x, y; // top-left corner of the window
    double vx, vy; // velocity, pixels per frame
};

class ParticleFilter
{
public:
    ParticleFilter(const ParticleParams &params, std::uint64_t seed);

    // Every particle at `box`, at rest.
    void reset(const Box &box);

    struct Step {
        Box box; // the window at the expectation
        std::int64_t merit = 0; // its figure of merit (fixed point)
    };
    // Constant-velocity prediction with noise, confined to `radius` around `box` and to the
    // image; measurement by eq. 15 on `map` (which must cover expand(box, radius) in bounds);
    // expectation; systematic resampling.
    Step step(const IndexMap &map, const Box &box, int radius, const Box &bounds,
        const Histogram &target, const std::vector<std::int64_t> &weights,
        WindowCost *cost = nullptr);

    const std::vector<Particle> &particles() const { return particles_; }

private:
    ParticleParams params_;
    Random random_;
    std::vector<Particle> particles_;
};

} // namespace cht
