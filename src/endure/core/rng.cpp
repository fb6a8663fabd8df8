#include "endure/core/rng.hpp"

#include <cmath>

namespace endure {

namespace {
constexpr std::uint64_t rotl(std::uint64_t x, int k) {
  return (x << k) | (x >> (64 - k));
}
}  // namespace

Rng::Rng(std::uint64_t seed, RngPurpose purpose, std::uint64_t index) {
  std::uint64_t key = mix64(seed) ^ mix64(static_cast<std::uint64_t>(purpose) << 32 ^ index);
  for (auto& s : s_) {
    key = mix64(key);
    s = key;
  }
}

Rng::result_type Rng::operator()() {
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double Rng::normal() {
  for (;;) {
    const double x1 = 2.0 * uniform01() - 1.0;
    const double x2 = 2.0 * uniform01() - 1.0;
    const double r2 = x1 * x1 + x2 * x2;
    if (r2 > 0.0 && r2 < 1.0) return x2 * std::sqrt(-2.0 * std::log(r2) / r2);
  }
}

double NumpyLegacyRng::rand() {
  const std::uint32_t a = static_cast<std::uint32_t>(mt_()) >> 5;
  const std::uint32_t b = static_cast<std::uint32_t>(mt_()) >> 6;
  return (a * 67108864.0 + b) / 9007199254740992.0;
}

double NumpyLegacyRng::randn() {
  if (has_gauss_) {
    has_gauss_ = false;
    return gauss_;
  }
  for (;;) {
    const double x1 = 2.0 * rand() - 1.0;
    const double x2 = 2.0 * rand() - 1.0;
    const double r2 = x1 * x1 + x2 * x2;
    if (r2 < 1.0 && r2 != 0.0) {
      const double f = std::sqrt(-2.0 * std::log(r2) / r2);
      gauss_ = f * x1;
      has_gauss_ = true;
      return f * x2;
    }
  }
}

}  // namespace endure
