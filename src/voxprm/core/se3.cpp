#include "voxprm/core/se3.h"

#include <limits>

#include "voxprm/core/error.h"

namespace voxprm {

Quat slerp(const Quat& from, const Quat& to, double t) {
  // OMPL SO3StateSpace::interpolate: flip to the shorter arc, then the standard formula,
  // falling back to the endpoint when the two are (almost) equal.
  double dq = from.coeffs().dot(to.coeffs());
  Eigen::Vector4d target = to.coeffs();
  if (dq < 0) {
    dq = -dq;
    target = -target;
  }
  const double theta = dq > 1.0 - 1e-9 ? 0.0 : std::acos(dq);
  if (std::abs(theta) < std::numeric_limits<float>::epsilon()) {
    Quat r;
    r.coeffs() = target;
    return r;
  }
  const double d = 1.0 / std::sin(theta);
  const double s0 = std::sin((1.0 - t) * theta);
  const double s1 = std::sin(t * theta);
  Quat r;
  r.coeffs() = (from.coeffs() * s0 + target * s1) * d;
  return r;
}

Se3Space::Se3Space(const Aabb& bounds, Se3Weights weights, double fraction)
    : bounds_(bounds), weights_(weights), fraction_(fraction) {
  VOXPRM_DEMAND(!bounds.empty(), "SE(3) bounds are empty");
  VOXPRM_DEMAND(fraction > 0 && fraction <= 1, "longest valid segment fraction out of (0, 1]");
  lvs_translation_ = fraction * bounds.extent().norm();
  lvs_rotation_ = fraction * (std::numbers::pi / 2);
}

Pose Se3Space::interpolate(const Pose& a, const Pose& b, double t) const {
  return Pose{a.p + (b.p - a.p) * t, slerp(a.q, b.q, t)};
}

unsigned Se3Space::validSegmentCount(const Pose& a, const Pose& b) const {
  const auto nt = static_cast<unsigned>(std::ceil((a.p - b.p).norm() / lvs_translation_));
  const auto nr = static_cast<unsigned>(std::ceil(rotationDistance(a.q, b.q) / lvs_rotation_));
  return std::max({nt, nr, 1u});
}

bool Se3Space::satisfiesBounds(const Pose& x) const {
  constexpr double eps = std::numeric_limits<double>::epsilon();
  for (int i = 0; i < 3; ++i)
    if (x.p[i] - eps > bounds_.max[i] || x.p[i] + eps < bounds_.min[i]) return false;
  return std::abs(x.q.squaredNorm() - 1.0) < 1e-9;
}

double Se3Space::maxExtent() const {
  return weights_.translation * bounds_.extent().norm() + weights_.rotation * std::numbers::pi / 2;
}

}  // namespace voxprm
