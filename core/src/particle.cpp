// SPDX-License-Identifier: LGPL-2.1-or-later
// The particle filter over the displacement, with incrementally measured particles.
#include "colorhisttrack/particle.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace cht
{

std::uint64_t Random::next()
{
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

double Random::uniform()
{
    return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0);
}

double Random::normal()
{
    double u1 = uniform();
    while (u1 <= 0.0)
        u1 = uniform();
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

ParticleFilter::ParticleFilter(const ParticleParams &params, std::uint64_t seed)
    : params_(params)
    , random_(seed)
{
}

void ParticleFilter::reset(const Box &box)
{
    particles_.assign(static_cast<std::size_t>(std::max(1, params_.count)),
        Particle{double(box.x), double(box.y), 0.0, 0.0});
}

ParticleFilter::Step ParticleFilter::step(const IndexMap &map, const Box &box, int radius,
    const Box &bounds, const Histogram &target, const std::vector<std::int64_t> &weights,
    WindowCost *cost)
{
    if (particles_.empty())
        reset(box);
    const DisplacementRange range = displacementRange(box, radius, bounds);
    const int n = static_cast<int>(particles_.size());

    // Predict: constant velocity plus noise, confined to the search window.
    std::vector<WindowPosition> positions(particles_.size());
    for (int i = 0; i < n; ++i) {
        Particle &p = particles_[static_cast<std::size_t>(i)];
        p.vx += params_.velocityNoise * random_.normal();
        p.vy += params_.velocityNoise * random_.normal();
        p.x += p.vx + params_.motionNoise * random_.normal();
        p.y += p.vy + params_.motionNoise * random_.normal();
        const double x0 = box.x + range.dxMin, x1 = box.x + range.dxMax;
        const double y0 = box.y + range.dyMin, y1 = box.y + range.dyMax;
        if (p.x < x0 || p.x > x1) {
            p.x = std::clamp(p.x, x0, x1);
            p.vx = 0.0;
        }
        if (p.y < y0 || p.y > y1) {
            p.y = std::clamp(p.y, y0, y1);
            p.vy = 0.0;
        }
        positions[static_cast<std::size_t>(i)]
            = {static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))};
    }

    // Measure in a serpentine order so that the window mostly slides a few lines.
    std::vector<int> order(particles_.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) {
        const WindowPosition &pa = positions[static_cast<std::size_t>(a)];
        const WindowPosition &pb = positions[static_cast<std::size_t>(b)];
        if (pa.y != pb.y)
            return pa.y < pb.y;
        return (pa.y & 1) ? pa.x > pb.x : pa.x < pb.x;
    });
    std::vector<WindowPosition> visit(order.size());
    for (std::size_t k = 0; k < order.size(); ++k)
        visit[k] = positions[static_cast<std::size_t>(order[k])];
    const std::vector<std::int64_t> measured
        = evaluateWindows(map, box.width, box.height, visit, target, weights, cost);
    std::vector<double> w(particles_.size(), 0.0);
    const std::int64_t best = *std::max_element(measured.begin(), measured.end());
    for (std::size_t k = 0; k < order.size(); ++k) {
        const double relative = best > 0 ? static_cast<double>(measured[k]) / best : 0.0;
        w[static_cast<std::size_t>(order[k])]
            = params_.sharpness == 1.0 ? relative : std::pow(relative, params_.sharpness);
    }

    // Normalise into a density; the position is its expectation (section 6).
    double total = std::accumulate(w.begin(), w.end(), 0.0);
    if (total <= 0.0) {
        std::fill(w.begin(), w.end(), 1.0);
        total = static_cast<double>(n);
    }
    double ex = 0.0, ey = 0.0;
    for (int i = 0; i < n; ++i) {
        ex += w[static_cast<std::size_t>(i)] * positions[static_cast<std::size_t>(i)].x;
        ey += w[static_cast<std::size_t>(i)] * positions[static_cast<std::size_t>(i)].y;
    }
    Step result;
    result.box = Box{static_cast<int>(std::lround(ex / total)),
        static_cast<int>(std::lround(ey / total)), box.width, box.height};

    // Systematic resampling.
    std::vector<Particle> resampled(particles_.size());
    const double stepSize = total / n;
    double u = random_.uniform() * stepSize;
    double cumulative = w[0];
    int j = 0;
    for (int i = 0; i < n; ++i) {
        while (u > cumulative && j < n - 1)
            cumulative += w[static_cast<std::size_t>(++j)];
        resampled[static_cast<std::size_t>(i)] = particles_[static_cast<std::size_t>(j)];
        u += stepSize;
    }
    particles_.swap(resampled);

    result.merit = evaluateWindows(
        map, box.width, box.height, {{result.box.x, result.box.y}}, target, weights)[0];
    return result;
}

} // namespace cht
