// SPDX-License-Identifier: LGPL-2.1-or-later
// Iterative radix-2 Cooley-Tukey FFT; 2-D as rows then columns.
#include "colorhisttrack/fft.h"

#include "vectorclones.h"

#include <algorithm>
#include <cmath>

namespace cht
{

namespace
{

constexpr double kPi = 3.14159265358979323846;

void makeTables(int n, std::vector<Complex> *twiddle, std::vector<int> *reverse)
{
    twiddle->resize(static_cast<std::size_t>(n / 2));
    for (int k = 0; k < n / 2; ++k) {
        const double a = -2.0 * kPi * k / n;
        (*twiddle)[k] = Complex(static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a)));
    }
    reverse->resize(static_cast<std::size_t>(n));
    int bits = 0;
    while ((1 << bits) < n)
        ++bits;
    for (int i = 0; i < n; ++i) {
        int r = 0;
        for (int b = 0; b < bits; ++b)
            r |= ((i >> b) & 1) << (bits - 1 - b);
        (*reverse)[i] = r;
    }
}

// One transform of n values spaced `step` apart. (Written with std::complex's operators and a
// non-const twiddle: GCC 12 makes this form about three times faster than spelled-out real
// arithmetic or a const twiddle, measured on 32 x 32 transforms.)
void fft1d(Complex *x, int n, int step, const std::vector<Complex> &twiddle,
    const std::vector<int> &reverse, bool inverse)
{
    for (int i = 0; i < n; ++i) {
        const int r = reverse[i];
        if (r > i)
            std::swap(x[i * step], x[r * step]);
    }
    for (int len = 2; len <= n; len <<= 1) {
        const int half = len / 2;
        const int stride = n / len;
        for (int start = 0; start < n; start += len) {
            for (int k = 0; k < half; ++k) {
                Complex w = twiddle[k * stride];
                if (inverse)
                    w = std::conj(w);
                Complex &a = x[(start + k) * step];
                Complex &b = x[(start + k + half) * step];
                const Complex t = w * b;
                b = a - t;
                a += t;
            }
        }
    }
}

} // namespace

int nearestPowerOfTwo(double value, int lo, int hi)
{
    int best = lo;
    double bestDistance = 1e300;
    for (int p = lo; p <= hi; p <<= 1) {
        const double d = std::abs(std::log2(std::max(value, 1e-9)) - std::log2(p));
        if (d < bestDistance) {
            bestDistance = d;
            best = p;
        }
    }
    return best;
}

Fft2d::Fft2d(int width, int height)
    : width_(width)
    , height_(height)
{
    makeTables(width_, &twiddleX_, &reverseX_);
    makeTables(height_, &twiddleY_, &reverseY_);
}

namespace
{

// The fast transform does the reference's arithmetic (referenceFft2d: rows, then columns,
// radix-2 decimation in time after a bit-reversal permutation) in another order: each 1-D pass
// runs on split real and imaginary planes whose *rows* are the sequences' elements, so that one
// butterfly combines two whole rows with one twiddle (contiguous loops the compiler vectorises)
// instead of two values `step` apart; the bit reversal is folded into the transposes that
// bring each axis into that layout. Every value goes through the same operations with the same
// operands, so the results are the reference's, except for the butterflies whose twiddle is
// 1 (k = 0 of every stage), which skip the product 1 * b - 0 * b': that may change the sign of
// a zero, never a value (the tests compare with ==, which equates the two zeros).
struct Planes {
    std::vector<float> re, im;
    void resize(std::size_t n)
    {
        re.resize(n);
        im.resize(n);
    }
};

// Scratch per thread: a transform is called many times a frame for each target, and
// allocating its buffers each time cost more than some of its passes.
Planes &scratchA()
{
    static thread_local Planes p;
    return p;
}
Planes &scratchB()
{
    static thread_local Planes p;
    return p;
}

// `rows` rows of `length` values each, in bit-reversed order: every stage of the radix-2
// transform along the rows' index, for all `length` columns at once.
CHT_VECTOR_CLONES void rowButterflies(
    float *re, float *im, int rows, int length, const std::vector<Complex> &twiddle, bool inverse)
{
    const std::size_t n = static_cast<std::size_t>(length);
    for (int len = 2; len <= rows; len <<= 1) {
        const int half = len / 2;
        const int stride = rows / len;
        for (int start = 0; start < rows; start += len) {
            for (int k = 0; k < half; ++k) {
                float *__restrict ar = re + static_cast<std::size_t>(start + k) * n;
                float *__restrict ai = im + static_cast<std::size_t>(start + k) * n;
                float *__restrict br = re + static_cast<std::size_t>(start + k + half) * n;
                float *__restrict bi = im + static_cast<std::size_t>(start + k + half) * n;
                if (k == 0) {
                    for (std::size_t j = 0; j < n; ++j) {
                        const float tr = br[j], ti = bi[j];
                        br[j] = ar[j] - tr;
                        bi[j] = ai[j] - ti;
                        ar[j] += tr;
                        ai[j] += ti;
                    }
                    continue;
                }
                const Complex w = twiddle[static_cast<std::size_t>(k) * stride];
                const float wr = w.real(), wi = inverse ? -w.imag() : w.imag();
                for (std::size_t j = 0; j < n; ++j) {
                    // std::complex's product without the NaN checks (-fcx-limited-range).
                    const float tr = wr * br[j] - wi * bi[j];
                    const float ti = wr * bi[j] + wi * br[j];
                    br[j] = ar[j] - tr;
                    bi[j] = ai[j] - ti;
                    ar[j] += tr;
                    ai[j] += ti;
                }
            }
        }
    }
}

} // namespace

template <typename Load> void Fft2d::run(const Load &load, bool inverse) const
{
    const int w = width_, h = height_;
    const std::size_t plane = static_cast<std::size_t>(w) * h;
    Planes &t = scratchA();
    Planes &d = scratchB();
    t.resize(plane);
    d.resize(plane);
    // The rows' transforms: column x of the input becomes row reverse(x) of t.
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::size_t at
                = static_cast<std::size_t>(reverseX_[static_cast<std::size_t>(x)]) * h + y;
            load(static_cast<std::size_t>(y) * w + x, &t.re[at], &t.im[at]);
        }
    rowButterflies(t.re.data(), t.im.data(), w, h, twiddleX_, inverse);
    // The columns' transforms: back to height rows of width values, row y from row reverse(y).
    for (int x = 0; x < w; ++x)
        for (int y = 0; y < h; ++y) {
            const std::size_t from = static_cast<std::size_t>(x) * h + y;
            const std::size_t to
                = static_cast<std::size_t>(reverseY_[static_cast<std::size_t>(y)]) * w + x;
            d.re[to] = t.re[from];
            d.im[to] = t.im[from];
        }
    rowButterflies(d.re.data(), d.im.data(), h, w, twiddleY_, inverse);
}

void Fft2d::transform(std::vector<Complex> &data, bool inverse) const
{
    run(
        [&](std::size_t i, float *re, float *im) {
            *re = data[i].real();
            *im = data[i].imag();
        },
        inverse);
    const Planes &d = scratchB();
    const std::size_t plane = data.size();
    if (inverse) {
        const float scale = 1.0f / static_cast<float>(width_ * height_);
        for (std::size_t i = 0; i < plane; ++i)
            data[i] = Complex(d.re[i] * scale, d.im[i] * scale);
    } else {
        for (std::size_t i = 0; i < plane; ++i)
            data[i] = Complex(d.re[i], d.im[i]);
    }
}

void Fft2d::inverseReal(const std::vector<Complex> &data, std::vector<float> *out) const
{
    run(
        [&](std::size_t i, float *re, float *im) {
            *re = data[i].real();
            *im = data[i].imag();
        },
        true);
    const Planes &d = scratchB();
    const std::size_t plane = data.size();
    const float scale = 1.0f / static_cast<float>(width_ * height_);
    out->resize(plane);
    for (std::size_t i = 0; i < plane; ++i)
        (*out)[i] = d.re[i] * scale;
}

CHT_VECTOR_CLONES void Fft2d::forwardRealPair(
    const float *a, const float *b, std::vector<Complex> *outA, std::vector<Complex> *outB) const
{
    const std::size_t plane = static_cast<std::size_t>(width_) * height_;
    run(
        [&](std::size_t i, float *re, float *im) {
            *re = a[i];
            *im = b[i];
        },
        false);
    const Planes &z = scratchB();
    outA->resize(plane);
    outB->resize(plane);
    const float *re = z.re.data(), *im = z.im.data();
    Complex *pa = outA->data(), *pb = outB->data();
    // Element k from Z(k) and Z(-k): conj Z(-k) = (nr, -ni) gives A; (Z(k) - conj Z(-k)) / 2i =
    // -i/2 (kr - nr, ki + ni) gives B. Column 0 mirrors onto itself, column x onto width - x
    // (a reversed run, which the compiler vectorises).
    const auto split = [&](std::size_t at, std::size_t mirror) {
        const float kr = re[at], ki = im[at], nr = re[mirror], ni = im[mirror];
        pa[at] = Complex(0.5f * (kr + nr), 0.5f * (ki - ni));
        pb[at] = Complex(0.5f * (ki + ni), -0.5f * (kr - nr));
    };
    for (int y = 0; y < height_; ++y) {
        const int ny = y == 0 ? 0 : height_ - y;
        const std::size_t row = static_cast<std::size_t>(y) * width_;
        const std::size_t mirrorRow = static_cast<std::size_t>(ny) * width_;
        split(row, mirrorRow);
        for (int x = 1; x < width_; ++x)
            split(row + x, mirrorRow + (width_ - x));
    }
}

void referenceFft2d(std::vector<Complex> &data, int width, int height, bool inverse)
{
    std::vector<Complex> twiddleX, twiddleY;
    std::vector<int> reverseX, reverseY;
    makeTables(width, &twiddleX, &reverseX);
    makeTables(height, &twiddleY, &reverseY);
    for (int y = 0; y < height; ++y)
        fft1d(data.data() + static_cast<std::size_t>(y) * width, width, 1, twiddleX, reverseX,
            inverse);
    for (int x = 0; x < width; ++x)
        fft1d(data.data() + x, height, width, twiddleY, reverseY, inverse);
    if (inverse) {
        const float scale = 1.0f / static_cast<float>(width * height);
        for (Complex &v : data)
            v *= scale;
    }
}

std::vector<Complex> naiveDft(const std::vector<Complex> &x, bool inverse)
{
    const int n = static_cast<int>(x.size());
    std::vector<Complex> out(x.size());
    for (int k = 0; k < n; ++k) {
        std::complex<double> sum = 0.0;
        for (int t = 0; t < n; ++t) {
            const double a = (inverse ? 2.0 : -2.0) * kPi * k * t / n;
            sum += std::complex<double>(x[t]) * std::complex<double>(std::cos(a), std::sin(a));
        }
        if (inverse)
            sum /= n;
        out[k] = Complex(static_cast<float>(sum.real()), static_cast<float>(sum.imag()));
    }
    return out;
}

} // namespace cht
