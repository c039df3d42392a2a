// SPDX-License-Identifier: LGPL-2.1-or-later
// A small radix-2 fast Fourier transform (1-D and 2-D, power-of-two sizes) for the template cue.
#pragma once

#include <complex>
#include <vector>

namespace cht
{

using Complex = std::complex<float>;

constexpr bool isPowerOfTwo(int n)
{
    return n > 0 && (n & (n - 1)) == 0;
}

// The power of two nearest to `value` on a log scale, clamped to [lo, hi] (both powers of two).
int nearestPowerOfTwo(double value, int lo, int hi);

// In-place transforms of one size. Forward: X(k) = sum_n x(n) e^(-2 pi i k n / N); the inverse
// divides by N, so inverse(forward(x)) = x.
class Fft2d
{
public:
    // Precondition: width and height are powers of two.
    Fft2d(int width, int height);
    int width() const { return width_; }
    int height() const { return height_; }
    // `data` holds height rows of width values.
    void forward(std::vector<Complex> &data) const { transform(data, false); }
    void inverse(std::vector<Complex> &data) const { transform(data, true); }
    // The forward transforms of two real planes `a` and `b` (height rows of width values each)
    // with one complex transform: z = a + i b, then A(k) = (Z(k) + conj Z(-k)) / 2 and
    // B(k) = (Z(k) - conj Z(-k)) / 2i. Equal to forward() of each up to rounding.
    void forwardRealPair(const float *a, const float *b, std::vector<Complex> *outA,
        std::vector<Complex> *outB) const;
    // The real parts of inverse(data), the same values, without changing `data`.
    void inverseReal(const std::vector<Complex> &data, std::vector<float> *out) const;

private:
    void transform(std::vector<Complex> &data, bool inverse) const;
    // The 2-D transform of the plane that load(i, &re, &im) reads, left in the calling thread's
    // scratch planes (fft.cpp).
    template <typename Load> void run(const Load &load, bool inverse) const;
    int width_, height_;
    std::vector<Complex> twiddleX_, twiddleY_; // e^(-2 pi i k / N), k < N/2
    std::vector<int> reverseX_, reverseY_; // bit-reversal permutations
};

// The plain row-then-column radix-2 transform (one 1-D transform at a time, `step` apart) that
// Fft2d must equal: the tests compare the two with ==.
void referenceFft2d(std::vector<Complex> &data, int width, int height, bool inverse);

// Plain O(N^2) discrete Fourier transform of one row: the reference the tests compare against.
std::vector<Complex> naiveDft(const std::vector<Complex> &x, bool inverse);

} // namespace cht
