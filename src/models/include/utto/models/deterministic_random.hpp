#pragma once
// Platform-independent pseudo-random numbers for the built-in models: SplitMix64 and FNV-1a,
// with Gaussian samples from the Box-Muller transform (no std:: distributions, whose output
// differs between standard libraries).

#include <cmath>
#include <cstdint>
#include <string_view>

namespace utto::models {

/// SplitMix64 (Steele, Lea, Flood 2014): a 64-bit counter-based generator.
class SplitMix64 {
  public:
    explicit SplitMix64(uint64_t seed) : state_(seed) {}
    /// The next 64 random bits.
    uint64_t Next() {
        uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
        return z ^ (z >> 31);
    }
    /// Uniform in (0, 1): 53 random bits, never 0.
    double Uniform() { return (static_cast<double>(Next() >> 11) + 0.5) * 0x1.0p-53; }
    /// Standard normal sample (Box-Muller, one value per two uniforms).
    double Gaussian() {
        const double r = std::sqrt(-2.0 * std::log(Uniform()));
        return r * std::cos(6.283185307179586 * Uniform());
    }

  private:
    uint64_t state_;
};

/// FNV-1a 64-bit hash of a byte string.
inline uint64_t Fnv1a64(std::string_view bytes, uint64_t basis = 0xCBF29CE484222325ULL) {
    uint64_t h = basis;
    for (unsigned char c : bytes) {
        h ^= c;
        h *= 0x100000001B3ULL;
    }
    return h;
}

}  // namespace utto::models
