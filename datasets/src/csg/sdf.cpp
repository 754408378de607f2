#include "csg/sdf.h"

#include <algorithm>
#include <cmath>

#include "hexflow/engine/errors.h"

namespace hexflow::datasets::csg {

namespace {

class Box final : public Sdf {
 public:
  Box(const Vec3& lo, const Vec3& hi, double r) : c_((lo + hi) / 2), half_((hi - lo) / 2 - Vec3::Constant(r)), r_(r) {
    HEXFLOW_ASSERT(half_.minCoeff() >= 0);
  }
  double eval(const Vec3& p) const override {
    const Vec3 q = (p - c_).cwiseAbs() - half_;
    return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0) - r_;
  }

 private:
  Vec3 c_, half_;
  double r_;
};

class Cylinder final : public Sdf {
 public:
  Cylinder(int axis, const Vec3& c, double r, double t0, double t1) : axis_(axis), c_(c), r_(r), t0_(t0), t1_(t1) {
    HEXFLOW_ASSERT(axis >= 0 && axis < 3 && r > 0 && t1 > t0);
  }
  double eval(const Vec3& p) const override {
    const int u = (axis_ + 1) % 3, v = (axis_ + 2) % 3;
    const double radial = std::hypot(p[u] - c_[u], p[v] - c_[v]) - r_;
    const double along = std::max(t0_ - p[axis_], p[axis_] - t1_);
    return std::hypot(std::max(radial, 0.0), std::max(along, 0.0)) + std::min(std::max(radial, along), 0.0);
  }

 private:
  int axis_;
  Vec3 c_;
  double r_, t0_, t1_;
};

class Sphere final : public Sdf {
 public:
  Sphere(const Vec3& c, double r) : c_(c), r_(r) {}
  double eval(const Vec3& p) const override { return (p - c_).norm() - r_; }

 private:
  Vec3 c_;
  double r_;
};

class Torus final : public Sdf {
 public:
  Torus(int axis, const Vec3& c, double major, double minor) : axis_(axis), c_(c), major_(major), minor_(minor) {
    HEXFLOW_ASSERT(axis >= 0 && axis < 3 && major > minor && minor > 0);
  }
  double eval(const Vec3& p) const override {
    const int u = (axis_ + 1) % 3, v = (axis_ + 2) % 3;
    const double ring = std::hypot(p[u] - c_[u], p[v] - c_[v]) - major_;
    return std::hypot(ring, p[axis_] - c_[axis_]) - minor_;
  }

 private:
  int axis_;
  Vec3 c_;
  double major_, minor_;
};

class HalfSpace final : public Sdf {
 public:
  HalfSpace(const Vec3& n, double offset) : n_(n.normalized()), offset_(offset / n.norm()) {}
  double eval(const Vec3& p) const override { return n_.dot(p) - offset_; }

 private:
  Vec3 n_;
  double offset_;
};

class RoundedRectPrism final : public Sdf {
 public:
  RoundedRectPrism(const Vec3& lo, const Vec3& hi, double r) : c_((lo + hi) / 2), half_((hi - lo) / 2), r_(r) {
    HEXFLOW_ASSERT(r >= 0 && r <= std::min(half_.x(), half_.y()));
  }
  double eval(const Vec3& p) const override {
    const double qx = std::abs(p.x() - c_.x()) - (half_.x() - r_), qy = std::abs(p.y() - c_.y()) - (half_.y() - r_);
    const double rect = std::hypot(std::max(qx, 0.0), std::max(qy, 0.0)) + std::min(std::max(qx, qy), 0.0) - r_;
    const double along = std::abs(p.z() - c_.z()) - half_.z();
    return std::hypot(std::max(rect, 0.0), std::max(along, 0.0)) + std::min(std::max(rect, along), 0.0);
  }

 private:
  Vec3 c_, half_;
  double r_;
};

class Union final : public Sdf {
 public:
  explicit Union(std::vector<SdfPtr> parts) : parts_(std::move(parts)) { HEXFLOW_ASSERT(!parts_.empty()); }
  double eval(const Vec3& p) const override {
    double d = parts_[0]->eval(p);
    for (std::size_t i = 1; i < parts_.size(); ++i) d = std::min(d, parts_[i]->eval(p));
    return d;
  }

 private:
  std::vector<SdfPtr> parts_;
};

class Intersection final : public Sdf {
 public:
  explicit Intersection(std::vector<SdfPtr> parts) : parts_(std::move(parts)) { HEXFLOW_ASSERT(!parts_.empty()); }
  double eval(const Vec3& p) const override {
    double d = parts_[0]->eval(p);
    for (std::size_t i = 1; i < parts_.size(); ++i) d = std::max(d, parts_[i]->eval(p));
    return d;
  }

 private:
  std::vector<SdfPtr> parts_;
};

class Difference final : public Sdf {
 public:
  Difference(SdfPtr a, std::vector<SdfPtr> holes) : a_(std::move(a)), holes_(std::move(holes)) {}
  double eval(const Vec3& p) const override {
    double d = a_->eval(p);
    for (const auto& h : holes_) d = std::max(d, -h->eval(p));
    return d;
  }

 private:
  SdfPtr a_;
  std::vector<SdfPtr> holes_;
};

}  // namespace

SdfPtr box(const Vec3& lo, const Vec3& hi, double rounding) { return std::make_shared<Box>(lo, hi, rounding); }
SdfPtr cylinder(int axis, const Vec3& center, double r, double t0, double t1) {
  return std::make_shared<Cylinder>(axis, center, r, t0, t1);
}
SdfPtr sphere(const Vec3& center, double r) { return std::make_shared<Sphere>(center, r); }
SdfPtr torus(int axis, const Vec3& center, double major, double minor) {
  return std::make_shared<Torus>(axis, center, major, minor);
}
SdfPtr half_space(const Vec3& normal, double offset) { return std::make_shared<HalfSpace>(normal, offset); }
SdfPtr rounded_rect_prism(const Vec3& lo, const Vec3& hi, double r) {
  return std::make_shared<RoundedRectPrism>(lo, hi, r);
}
SdfPtr unite(std::vector<SdfPtr> parts) { return std::make_shared<Union>(std::move(parts)); }
SdfPtr intersect(std::vector<SdfPtr> parts) { return std::make_shared<Intersection>(std::move(parts)); }
SdfPtr subtract(SdfPtr a, std::vector<SdfPtr> holes) { return std::make_shared<Difference>(std::move(a), std::move(holes)); }

}  // namespace hexflow::datasets::csg
