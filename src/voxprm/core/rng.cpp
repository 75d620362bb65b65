#include "voxprm/core/rng.h"

#include <cmath>
#include <numbers>

namespace voxprm {

namespace {
__extension__ typedef unsigned __int128 u128;  // GCC/Clang extension, for Lemire's method
}

std::uint64_t Rng::mix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::uint64_t Rng::below(std::uint64_t n) {
  // Lemire, "Fast random integer generation in an interval" (2019).
  u128 m = static_cast<u128>(next()) * n;
  auto low = static_cast<std::uint64_t>(m);
  if (low < n) {
    const std::uint64_t threshold = -n % n;
    while (low < threshold) {
      m = static_cast<u128>(next()) * n;
      low = static_cast<std::uint64_t>(m);
    }
  }
  return static_cast<std::uint64_t>(m >> 64);
}

double Rng::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u, v, s;
  do {
    u = 2.0 * uniform01() - 1.0;
    v = 2.0 * uniform01() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double f = std::sqrt(-2.0 * std::log(s) / s);
  spare_ = v * f;
  has_spare_ = true;
  return u * f;
}

Quat Rng::rotation() {
  // Shoemake, "Uniform random rotations", Graphics Gems III (1992); as OMPL's SO3 sampler.
  const double x0 = uniform01();
  const double r1 = std::sqrt(1.0 - x0), r2 = std::sqrt(x0);
  const double t1 = 2.0 * std::numbers::pi * uniform01();
  const double t2 = 2.0 * std::numbers::pi * uniform01();
  return Quat(std::cos(t2) * r2, std::sin(t1) * r1, std::cos(t1) * r1, std::sin(t2) * r2);
}

Vec3 Rng::inBox(const Aabb& box) {
  const double x = uniform(box.min.x(), box.max.x());
  const double y = uniform(box.min.y(), box.max.y());
  const double z = uniform(box.min.z(), box.max.z());
  return {x, y, z};
}

}  // namespace voxprm
