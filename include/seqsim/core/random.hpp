#pragma once
/// \file
/// Deterministic random numbers: the same seed gives the same stream on every machine,
/// standard library and thread count (std:: distributions are not portable, so none are used).

#include <cstdint>
#include <string_view>

namespace seqsim {

/// SplitMix64 step (Steele, Lea, Flood 2014): a good 64-bit mixer for deriving seeds.
constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// FNV-1a hash of a name, so each descriptor draws from its own stream.
constexpr std::uint64_t hash_name(std::string_view name) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (char c : name) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ull;
  return h;
}

/// Seed for one (run seed, frame, stream, chunk): every random choice in seqsim goes through it.
constexpr std::uint64_t derive_seed(std::uint64_t run_seed, std::uint64_t frame_index,
                                    std::uint64_t stream, std::uint64_t chunk = 0) {
  return splitmix64(splitmix64(splitmix64(run_seed ^ splitmix64(frame_index)) ^ stream) ^ chunk);
}

/// The seed of every frame of a run of seed \p run_seed: one for all frames (common random
/// numbers), so a mesh draws the same wherever it stands in the input
/// (docs/architecture.md, "Determinism").
constexpr std::uint64_t frame_seed(std::uint64_t run_seed) { return derive_seed(run_seed, 0, 0); }

/// xoshiro256** 1.0 (Blackman and Vigna 2018), seeded through SplitMix64.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) {
    for (auto& s : state_) {
      seed = splitmix64(seed);
      s = seed;
    }
  }
  std::uint64_t next() {
    const std::uint64_t result = rotl(state_[1] * 5, 7) * 9;
    const std::uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl(state_[3], 45);
    return result;
  }
  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t state_[4];
};

}  // namespace seqsim
