// Copyright 2026 The pomcpe Authors.
//
// A small, fast, seedable pseudo-random generator shared by the planner, the
// domains and the experiment runner. Results must be reproducible bit for bit
// from a seed on every platform, which rules out std::uniform_*_distribution
// (their algorithms are implementation-defined). xoshiro256++ (Blackman &
// Vigna, 2019) seeded through SplitMix64.

#ifndef POMCPE_RANDOM_H_
#define POMCPE_RANDOM_H_

#include <array>
#include <cmath>
#include <cstdint>

namespace pomcpe {

// SplitMix64 finaliser: a bijective 64-bit mix. Also used to derive
// independent seeds (episode i of run seed s: Mix(s ^ Mix(i))).
inline uint64_t Mix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Derives a child seed from a parent seed and a stream number.
inline uint64_t DeriveSeed(uint64_t seed, uint64_t stream) {
  return Mix64(seed ^ Mix64(stream + 0x632be59bd9b4e019ULL));
}

class Rng {
 public:
  // The generator's whole state: what a stored session keeps so that its
  // restored copy draws the same numbers. Never all zero.
  using State = std::array<uint64_t, 4>;

  explicit Rng(uint64_t seed) {
    for (uint64_t& word : s_) {
      seed = Mix64(seed);
      word = seed;
    }
  }

  uint64_t Next() {
    const uint64_t result = Rotl(s_[0] + s_[3], 23) + s_[0];
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = Rotl(s_[3], 45);
    return result;
  }

  // Uniform in [0, n); n > 0. Lemire's multiply-shift: the bias is below
  // n / 2^64, far under anything a simulation could detect.
  uint32_t Uniform(uint32_t n) {
    return static_cast<uint32_t>(
        (static_cast<unsigned __int128>(Next()) * n) >> 64);
  }

  // Uniform in [0, 1) with 53 random bits.
  double UniformDouble() { return (Next() >> 11) * 0x1.0p-53; }

  // True with probability p.
  bool Bernoulli(double p) { return UniformDouble() < p; }

  // A standard normal draw: Box-Muller, keeping one of the pair, so that
  // the generator's state stays its four words (a checkpoint holds them).
  // Two uniform draws per call.
  double Normal() {
    const double u1 = 1.0 - UniformDouble();  // (0, 1]: the log is finite
    const double u2 = UniformDouble();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

  State state() const { return {s_[0], s_[1], s_[2], s_[3]}; }
  // A generator that continues from `state` (which must not be all zero:
  // xoshiro's one fixed point).
  static Rng FromState(const State& state) {
    Rng rng(0);
    for (int i = 0; i < 4; ++i) rng.s_[i] = state[i];
    return rng;
  }
  static bool ValidState(const State& state) {
    return (state[0] | state[1] | state[2] | state[3]) != 0;
  }

  friend bool operator==(const Rng& a, const Rng& b) {
    for (int i = 0; i < 4; ++i) {
      if (a.s_[i] != b.s_[i]) return false;
    }
    return true;
  }

 private:
  static uint64_t Rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t s_[4];
};

}  // namespace pomcpe

#endif  // POMCPE_RANDOM_H_
