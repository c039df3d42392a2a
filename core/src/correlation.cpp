// SPDX-License-Identifier: LGPL-2.1-or-later
// The template cue's correlation filter, trained and applied in the Fourier domain.
#include "colorhisttrack/correlation.h"

#include "vectorclones.h"

#include <algorithm>
#include <cmath>

namespace cht
{

namespace
{
constexpr double kPi = 3.14159265358979323846;
} // namespace

CHT_VECTOR_CLONES void CorrelationFilter::transform(const FeatureMap &features, Spectra *out) const
{
    const std::size_t plane = static_cast<std::size_t>(features.width) * features.height;
    out->resize(static_cast<std::size_t>(features.channels));
    // The channels are real: two at a time share one complex transform.
    static thread_local std::vector<float> a, b;
    a.resize(plane);
    b.resize(plane);
    for (int c = 0; c < features.channels; c += 2) {
        const float *srcA = features.channel(c);
        for (std::size_t i = 0; i < plane; ++i)
            a[i] = srcA[i] * window_[i];
        if (c + 1 < features.channels) {
            const float *srcB = features.channel(c + 1);
            for (std::size_t i = 0; i < plane; ++i)
                b[i] = srcB[i] * window_[i];
            fft_->forwardRealPair(a.data(), b.data(), &(*out)[c], &(*out)[c + 1]);
        } else {
            std::vector<Complex> unused;
            std::fill(b.begin(), b.end(), 0.0f);
            fft_->forwardRealPair(a.data(), b.data(), &(*out)[c], &unused);
        }
    }
}

void CorrelationFilter::init(const FeatureMap &features, double targetCellsW, double targetCellsH,
    const CorrelationParams &params)
{
    params_ = params;
    const int w = features.width, h = features.height;
    fft_ = std::make_unique<Fft2d>(w, h);
    window_.resize(static_cast<std::size_t>(w) * h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            window_[static_cast<std::size_t>(y) * w + x]
                = static_cast<float>((0.5 - 0.5 * std::cos(2 * kPi * (x + 0.5) / w))
                    * (0.5 - 0.5 * std::cos(2 * kPi * (y + 0.5) / h)));
    const double sigma = std::max(0.5, params.sigmaFactor * std::sqrt(targetCellsW * targetCellsH));
    label_.resize(window_.size());
    for (int y = 0; y < h; ++y) {
        const int dy = y < h / 2 ? y : y - h;
        for (int x = 0; x < w; ++x) {
            const int dx = x < w / 2 ? x : x - w;
            label_[static_cast<std::size_t>(y) * w + x] = Complex(
                static_cast<float>(std::exp(-0.5 * (dx * dx + dy * dy) / (sigma * sigma))), 0.0f);
        }
    }
    fft_->forward(label_);
    numerator_.clear();
    denominator_.clear();
    update(features, 1.0);
}

void CorrelationFilter::update(const FeatureMap &features, double rate)
{
    static thread_local Spectra spectra; // scratch: no allocation per call
    transform(features, &spectra);
    update(spectra, rate);
}

CHT_VECTOR_CLONES_AVX2 void CorrelationFilter::update(const Spectra &spectra, double rate)
{
    const std::size_t plane = label_.size();
    const float r = static_cast<float>(rate);
    const bool fresh = numerator_.empty();
    if (fresh) {
        numerator_.assign(spectra.size(), std::vector<Complex>(plane));
        denominator_.assign(plane, 0.0f);
    }
    std::vector<float> energy(plane, 0.0f);
    for (std::size_t c = 0; c < spectra.size(); ++c) {
        const Complex *x = spectra[c].data();
        Complex *num = numerator_[c].data();
        for (std::size_t i = 0; i < plane; ++i) {
            // n = G conj(X), written out (std::complex's product checks for NaN).
            const float gr = label_[i].real(), gi = label_[i].imag();
            const float xr = x[i].real(), xi = x[i].imag();
            const Complex n(gr * xr + gi * xi, gi * xr - gr * xi);
            num[i] = fresh ? n
                           : Complex((1 - r) * num[i].real() + r * n.real(),
                               (1 - r) * num[i].imag() + r * n.imag());
            energy[i] += xr * xr + xi * xi;
        }
    }
    for (std::size_t i = 0; i < plane; ++i)
        denominator_[i] = fresh ? energy[i] : (1 - r) * denominator_[i] + r * energy[i];
}

void CorrelationFilter::respond(const FeatureMap &features, std::vector<float> *response) const
{
    Spectra spectra;
    transform(features, &spectra);
    respond(spectra, response);
}

CHT_VECTOR_CLONES void CorrelationFilter::respond(
    const Spectra &spectra, std::vector<float> *response) const
{
    const std::size_t plane = label_.size();
    // Scratch per thread (the tracker calls this several times a frame).
    static thread_local std::vector<float> sumRe, sumIm;
    sumRe.assign(plane, 0.0f);
    sumIm.assign(plane, 0.0f);
    for (std::size_t c = 0; c < spectra.size(); ++c) {
        const Complex *num = numerator_[c].data();
        const Complex *x = spectra[c].data();
        for (std::size_t i = 0; i < plane; ++i) {
            sumRe[i] += num[i].real() * x[i].real() - num[i].imag() * x[i].imag();
            sumIm[i] += num[i].real() * x[i].imag() + num[i].imag() * x[i].real();
        }
    }
    const float lambda = static_cast<float>(params_.lambda);
    static thread_local std::vector<Complex> sum;
    sum.resize(plane);
    for (std::size_t i = 0; i < plane; ++i) {
        const float d = 1.0f / (denominator_[i] + lambda);
        sum[i] = Complex(sumRe[i] * d, sumIm[i] * d);
    }
    fft_->inverseReal(sum, response);
}

float CorrelationFilter::sampleResponse(
    const std::vector<float> &response, int width, int height, double du, double dv)
{
    const double fu = std::floor(du), fv = std::floor(dv);
    const float au = static_cast<float>(du - fu), av = static_cast<float>(dv - fv);
    auto at = [&](int u, int v) {
        u = ((u % width) + width) % width;
        v = ((v % height) + height) % height;
        return response[static_cast<std::size_t>(v) * width + u];
    };
    const int u0 = static_cast<int>(fu), v0 = static_cast<int>(fv);
    const float top = at(u0, v0) * (1 - au) + at(u0 + 1, v0) * au;
    const float bottom = at(u0, v0 + 1) * (1 - au) + at(u0 + 1, v0 + 1) * au;
    return top * (1 - av) + bottom * av;
}

void CorrelationFilter::sampleResponseGrid(const std::vector<float> &response, int width,
    int height, const std::vector<double> &us, const std::vector<double> &vs, double reachU,
    double reachV, std::vector<float> *out)
{
    // One axis' cells and weights, as sampleResponse works them out.
    struct Tap {
        int lo, hi; // wrapped cell indices
        float frac;
        bool inside;
    };
    auto taps = [](const std::vector<double> &d, int size, double reach) {
        std::vector<Tap> t(d.size());
        for (std::size_t i = 0; i < d.size(); ++i) {
            const double f = std::floor(d[i]);
            const int c = static_cast<int>(f);
            t[i] = Tap{((c % size) + size) % size, (((c + 1) % size) + size) % size,
                static_cast<float>(d[i] - f), std::abs(d[i]) <= reach};
        }
        return t;
    };
    const std::vector<Tap> cu = taps(us, width, reachU), cv = taps(vs, height, reachV);
    out->assign(us.size() * vs.size(), 0.0f);
    for (std::size_t j = 0; j < cv.size(); ++j) {
        if (!cv[j].inside)
            continue;
        const float *r0 = response.data() + static_cast<std::size_t>(cv[j].lo) * width;
        const float *r1 = response.data() + static_cast<std::size_t>(cv[j].hi) * width;
        const float av = cv[j].frac;
        float *row = out->data() + j * us.size();
        for (std::size_t i = 0; i < cu.size(); ++i) {
            if (!cu[i].inside)
                continue;
            const float au = cu[i].frac;
            const float top = r0[cu[i].lo] * (1 - au) + r0[cu[i].hi] * au;
            const float bottom = r1[cu[i].lo] * (1 - au) + r1[cu[i].hi] * au;
            row[i] = top * (1 - av) + bottom * av;
        }
    }
}

} // namespace cht
