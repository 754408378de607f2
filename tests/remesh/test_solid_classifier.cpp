// The inside test's far cells against the closest-point classification they shortcut.
#include <gtest/gtest.h>

#include "hexflow/datasets/catalog.h"
#include "remesh/solid_classifier.h"
#include "remesh_test_support.h"

namespace hexflow {
namespace {

using kernels::detail::SolidClassifier;

// Points spread over the bounding box (and a little beyond), plus points near the surface.
std::vector<Vec3> probes(const TriSurface& s, std::size_t n) {
  const BoundingBox b = bounding_box(s.points);
  const Vec3 lo = b.min - 0.05 * b.extent(), span = 1.1 * b.extent();
  std::vector<Vec3> out;
  auto unit = [](std::uint64_t i, std::uint64_t stream) { return 0.5 * (test::hash_unit(i, stream) + 1); };  // [0, 1)
  for (std::uint64_t i = 0; i < n; ++i)
    out.push_back(lo + Vec3(unit(i, 1), unit(i, 2), unit(i, 3)).cwiseProduct(span));
  for (std::uint64_t i = 0; i < s.points.size(); i += 7)
    out.push_back(s.points[i] + 1e-3 * b.diagonal() * Vec3(test::hash_unit(i, 4) - 0.5, test::hash_unit(i, 5) - 0.5,
                                                            test::hash_unit(i, 6) - 0.5));
  return out;
}

class SolidClassifierCells : public ::testing::TestWithParam<std::string> {};

TEST_P(SolidClassifierCells, AgreeWithTheClosestPointTest) {
  const TriSurface s = datasets::make_model(GetParam(), 0).surface;
  const SolidClassifier solid(s);
  const BoundingBox b = bounding_box(s.points);
  std::size_t far = 0;
  for (const Vec3& p : probes(s, 20000)) {
    const SolidClassifier::Query q = solid.query(p);
    EXPECT_EQ(solid.inside(p), q.inside) << GetParam() << " at " << p.transpose();
    bool in = false;
    if (solid.far_side(p, 0.0, in)) {
      ++far;
      EXPECT_EQ(in, q.inside) << GetParam() << " at " << p.transpose();
      EXPECT_GT(q.distance, 0.0);
      // The far cell's clearance is a lower bound of the distance: a larger threshold than the
      // distance is never vouched for.
      bool in2 = false;
      EXPECT_FALSE(solid.far_side(p, q.distance * (1 + 1e-12) + 1e-300, in2)) << GetParam();
    }
    if (!b.contains(p)) {
      EXPECT_FALSE(solid.far_side(p, 0.0, in));
    }
  }
  // The grid does its job: most points of the box are decided without a query.
  EXPECT_GT(far, 5000u) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(Models, SolidClassifierCells,
                         ::testing::Values("box", "holed_box", "tube", "cylinder", "bracket"),
                         [](const auto& param_info) { return param_info.param; });

}  // namespace
}  // namespace hexflow
