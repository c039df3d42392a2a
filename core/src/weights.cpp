// SPDX-License-Identifier: LGPL-2.1-or-later
// The colour weighting vector w (eqs. 7-13).
#include "colorhisttrack/weights.h"

#include <algorithm>
#include <cmath>

namespace cht
{

double gaussWeight(int distance, double sigma)
{
    return std::exp(-0.5 * (distance * distance) / (sigma * sigma));
}

NeighbourCounts countNeighbours(const Histogram &target, const Histogram &background, int colorBits,
    int channels, std::uint32_t index)
{
    NeighbourCounts counts;
    const int side = 1 << colorBits;
    const int mask = side - 1;
    int c[3] = {0, 0, 0};
    if (channels == 1) {
        c[2] = static_cast<int>(index);
    } else {
        c[0] = static_cast<int>(index >> (2 * colorBits)) & mask;
        c[1] = static_cast<int>(index >> colorBits) & mask;
        c[2] = static_cast<int>(index) & mask;
    }
    const int firstAxis = channels == 1 ? 2 : 0;
    for (int d0 = -1; d0 <= 1; ++d0) {
        for (int d1 = -1; d1 <= 1; ++d1) {
            for (int d2 = -1; d2 <= 1; ++d2) {
                const int d[3] = {d0, d1, d2};
                bool inside = true;
                int distance = 0;
                std::uint32_t j = 0;
                for (int a = 0; a < 3; ++a) {
                    if (a < firstAxis && d[a] != 0) {
                        inside = false; // grey has only the third axis
                        break;
                    }
                    const int v = c[a] + d[a];
                    if (v < 0 || v > mask) {
                        inside = false; // outside the colour cube: no such colour
                        break;
                    }
                    distance += std::abs(d[a]);
                    j = (j << colorBits) | static_cast<std::uint32_t>(v);
                }
                if (!inside)
                    continue;
                if (background[j] == 0)
                    ++counts.e1[distance];
                if (target[j] > background[j])
                    ++counts.e2[distance];
            }
        }
    }
    return counts;
}

std::vector<double> computeWeights(const Histogram &target, const Histogram &background,
    int colorBits, int channels, const WeightParams &params)
{
    double gauss[4];
    for (int v = 0; v < 4; ++v)
        gauss[v] = gaussWeight(v, params.gaussSigma);
    std::vector<double> weights(target.size(), 0.0);
    for (std::uint32_t i = 0; i < target.size(); ++i) {
        const double ht = target[i];
        const double hb = background[i];
        if (target[i] == 0)
            continue; // eq. 7, last case
        if (target[i] <= background[i]) {
            weights[i] = ht / hb; // w3, eq. 10
            continue;
        }
        const NeighbourCounts n = countNeighbours(target, background, colorBits, channels, i);
        double sum = 0.0;
        if (background[i] == 0) {
            for (int v = 0; v < 4; ++v)
                sum += gauss[v] * n.e1[v];
            weights[i] = std::min(ht * sum, params.wMax); // w1, eq. 8
        } else {
            for (int v = 0; v < 4; ++v)
                sum += gauss[v] * n.e2[v];
            weights[i] = std::min(ht / (4.0 * hb) * sum, params.wMax); // w2, eq. 9
        }
    }
    return weights;
}

std::vector<std::int64_t> toFixedWeights(const std::vector<double> &weights)
{
    std::vector<std::int64_t> fixed(weights.size());
    constexpr double scale = static_cast<double>(1LL << kWeightFractionBits);
    for (std::size_t i = 0; i < weights.size(); ++i)
        fixed[i] = std::llround(weights[i] * scale);
    return fixed;
}

double fixedToDouble(std::int64_t value)
{
    return static_cast<double>(value) / static_cast<double>(1LL << kWeightFractionBits);
}

} // namespace cht
