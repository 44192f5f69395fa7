// Seeds: every random draw of an augmentation comes from one 64-bit seed derived from
// (run seed, example name, augmentation index, attempt) by a fixed hash, so results do not depend
// on thread count, order of work, sharding or platform:
//   seed = splitmix64(splitmix64(splitmix64(run_seed ^ fnv1a64(name)) ^ index) ^ attempt)
// Draws use std::mt19937_64 (its sequence is fixed by the standard) and our own mappings to [0, 1)
// and to normals; std::uniform_real_distribution and std::normal_distribution are avoided because
// their outputs are implementation-defined.
#pragma once

#include <cstdint>
#include <random>
#include <string_view>
#include <vector>

namespace augment {

std::uint64_t fnv1a64(std::string_view text);
std::uint64_t splitmix64(std::uint64_t x);
std::uint64_t augmentationSeed(std::uint64_t run_seed, std::string_view example_name, int index,
                               int attempt);

// A portable random source over std::mt19937_64.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  double uniform01();                    // [0, 1) with 53 random bits
  double uniform(double lo, double hi);  // lo + (hi − lo) · uniform01()
  double normal();                       // standard normal, Box–Muller (both values used)

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0;
};

}  // namespace augment

namespace augment {

// A permutation of 0 … n−1 drawn from rng (Fisher–Yates, one draw per position from the back).
std::vector<int> randomPermutation(int n, Rng& rng);

}  // namespace augment
