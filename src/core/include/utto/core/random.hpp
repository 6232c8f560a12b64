#pragma once
// The project's one pseudo-random generator: splitmix64 (Steele, Lea, Flood 2014) with its own
// uniform and normal draws, so that a seed gives the same numbers with every compiler and
// standard library (std:: distributions differ between them).

#include <cmath>
#include <cstdint>
#include <numbers>
#include <string_view>

namespace utto::core {

/// One splitmix64 step: a bijective 64-bit mix of `x`.
constexpr uint64_t Mix64(uint64_t x) {
    x += 0x9E3779B97F4A7C15ULL;
    x = (x ^ (x >> 30U)) * 0xBF58476D1CE4E5B9ULL;
    x = (x ^ (x >> 27U)) * 0x94D049BB133111EBULL;
    return x ^ (x >> 31U);
}

/// Combines two keys into one, order-sensitive (counter-based streams: seed, frame, pixel).
constexpr uint64_t HashCombine(uint64_t a, uint64_t b) {
    return Mix64(a ^ Mix64(b + 0x632BE59BD9B4E019ULL));
}

/// Maps 64 random bits to a double in [0, 1) with 53 bits of precision.
constexpr double BitsToUnit(uint64_t bits) { return static_cast<double>(bits >> 11U) * 0x1.0p-53; }

/// Sequential splitmix64 generator with uniform, integer, normal and choice draws.
class Rng {
  public:
    explicit Rng(uint64_t seed) : state_(seed) {}
    /// Next 64 random bits.
    uint64_t Next() {
        state_ += 0x9E3779B97F4A7C15ULL;
        uint64_t z = state_;
        z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
        z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
        return z ^ (z >> 31U);
    }
    /// Uniform double in [0, 1).
    double Unit() { return BitsToUnit(Next()); }
    /// Uniform double in (0, 1): 53 random bits offset by half a step, never 0 (for logarithms).
    double OpenUnit() { return (static_cast<double>(Next() >> 11U) + 0.5) * 0x1.0p-53; }
    /// Uniform double in [lo, hi).
    double Uniform(double lo, double hi) { return lo + (hi - lo) * Unit(); }
    /// Uniform integer in [lo, hi] (inclusive); lo <= hi.
    int Int(int lo, int hi) {
        const auto span = static_cast<uint64_t>(static_cast<int64_t>(hi) - lo + 1);
        return lo + static_cast<int>(Next() % span);
    }
    /// True with probability p.
    bool Chance(double p) { return Unit() < p; }
    /// Standard normal draw (Box-Muller on 1 - Unit() and Unit(), one value per call).
    double Normal() {
        const double u1 = 1.0 - Unit();  // (0, 1]
        const double u2 = Unit();
        return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
    }
    /// Standard normal draw (Box-Muller on two OpenUnit() draws, the radius's first; one value per
    /// call): the built-in models' initialisations and sampling noise.
    double NormalFromOpenUnits() {
        const double r = std::sqrt(-2.0 * std::log(OpenUnit()));
        const double u2 = OpenUnit();
        return r * std::cos(2.0 * std::numbers::pi * u2);
    }
    /// A generator for an independent sub-stream named by `key`.
    [[nodiscard]] Rng Fork(uint64_t key) const { return Rng(HashCombine(state_, key)); }

  private:
    uint64_t state_;
};

/// Stateless standard normal from a counter key (two hashed uniforms, Box-Muller).
inline double NormalFromKey(uint64_t key) {
    const double u1 = 1.0 - BitsToUnit(Mix64(key));
    const double u2 = BitsToUnit(Mix64(key ^ 0xD1B54A32D192ED03ULL));
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

/// FNV-1a 64-bit hash of a byte string: a seed from a name (a word, a template, a scene).
inline uint64_t Fnv1a64(std::string_view bytes, uint64_t basis = 0xCBF29CE484222325ULL) {
    uint64_t h = basis;
    for (unsigned char c : bytes) {
        h ^= c;
        h *= 0x100000001B3ULL;
    }
    return h;
}

}  // namespace utto::core
