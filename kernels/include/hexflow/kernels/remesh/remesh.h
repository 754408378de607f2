/// Stage 3a: remesh the boundary dT with the boundary points of P (restricted Delaunay
/// triangulation, then Hausdorff refinement, paper 3.1 / Algorithm 1 as corrected in
/// algorithms.md 6.4).
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "hexflow/engine/surface_mesh.h"

namespace hexflow::kernels {

/// Lengths are fractions of h, the average input edge length.
struct RemeshParams {
  double h = 0;                 ///< average input edge length; <= 0: that of the boundary surface
  double epsilon = 0.2;         ///< Hausdorff target (and surface sample spacing), x h
  double batch_spacing = 2.0;   ///< epsilon': least distance between points added in one batch, x h
  double boundary_tolerance = 1e-3;  ///< auto-tagging distance when on_boundary is empty, x h
  double repair_spacing = 0.5;  ///< least distance between repair points added in one round, x h
  int max_rounds = 64;          ///< refinement rounds (each adds one batch)
  int max_repair_rounds = 128;  ///< rounds that insert points to make the surface manifold (thin parts need many)
  /// Repair rounds after which a repair inserts the surface Delaunay ball centre of every facet
  /// of a defect (a quarter of repair_spacing apart), not only of its largest one: defects left
  /// after that many rounds sit on features thinner than the spacing.
  int dense_repairs_after = 16;
};

namespace detail {
class SolidClassifier;
}

/// What the refinement needs of dT alone: the checked surface and its closest-point tree with
/// pseudonormals (inside/outside). It does not depend on P, so the pipeline builds it beside the
/// frame field and PGP.
class RemeshSupport {
 public:
  /// Throws GeometryError if `boundary` is not closed, manifold and outward oriented. The
  /// surface must outlive the support.
  explicit RemeshSupport(const TriSurface& boundary);
  ~RemeshSupport();
  RemeshSupport(RemeshSupport&&) noexcept;
  RemeshSupport& operator=(RemeshSupport&&) noexcept;

  const TriSurface& boundary() const { return *boundary_; }
  const detail::SolidClassifier& solid() const { return *solid_; }

 private:
  const TriSurface* boundary_;
  std::unique_ptr<detail::SolidClassifier> solid_;
};

struct RemeshInput {
  const TriSurface& boundary;               ///< dT: closed, manifold, outward oriented
  std::span<const Vec3> points;             ///< P, in a deterministic order
  std::span<const std::uint8_t> on_boundary;  ///< 1 where the point lies on dT; empty: tag the
                                              ///< points within boundary_tolerance of dT
  const RemeshSupport* support = nullptr;   ///< of `boundary`, built earlier; null: built here
};

/// Two-sided Hausdorff distance between dT and the remeshed border, measured on samples.
struct HausdorffDistances {
  double dist1 = 0;  ///< max over the border (samples at epsilon) of the distance to dT
  double dist2 = 0;  ///< max over the samples of dT of the distance to the border
  double dist1_rel = 0, dist2_rel = 0;  ///< divided by the bounding-box diagonal of dT (paper's tables)
};

struct RemeshResult {
  /// The remeshed dT: points = the input points, then the added ones (refinement, repairs);
  /// triangles over those ids, outward, closed, 2-manifold, free of self-intersections. Points
  /// that are not border vertices (interior points of P) are carried along unreferenced.
  TriSurface border;
  std::vector<std::uint8_t> on_boundary;  ///< per border point: 1 for the seeds (tagged input points, minus
                                          ///< exact duplicates, and the added points)
  std::size_t num_input_points = 0;

  double h = 0;                 ///< the h actually used
  double epsilon = 0;           ///< absolute Hausdorff target (epsilon x h)
  double bbox_diagonal = 0;     ///< of dT
  HausdorffDistances before;    ///< of the first restricted Delaunay triangulation
  HausdorffDistances after;     ///< of the returned border
  bool converged = false;       ///< every dT sample within epsilon of the border

  std::size_t boundary_points = 0;    ///< input points used as seeds
  std::size_t duplicate_points = 0;   ///< boundary points equal to an earlier one (not used as seeds)
  std::size_t refinement_points = 0;  ///< dT samples added by Algorithm 1
  std::size_t repair_points = 0;      ///< points added to make the surface manifold
  std::size_t repaired_defects = 0;   ///< non-manifold edges/vertices met (summed over rounds)
  std::size_t repair_rounds = 0;      ///< rounds that inserted repair points
  std::size_t degenerate_flips = 0;   ///< edge flips that removed zero-area triangles (collinear seeds)
  std::size_t unused_seeds = 0;       ///< seeds that are no border vertex (restricted cell empty)
  std::size_t samples = 0;            ///< size of the fixed sample set of dT
  std::size_t rounds = 0;             ///< restricted Delaunay triangulations built
  /// Wall time of the restricted Delaunay triangulations (all rounds) and of the Hausdorff
  /// distances (samples both ways, all rounds), for the stage's profile; not part of the result.
  double restricted_delaunay_seconds = 0;
  double distance_seconds = 0;
  /// How the rounds' Delaunay triangulations were cut (by the thread count: not part of the
  /// result either): slabs of the last round, seeds it triangulated again across the cuts, and
  /// rounds whose slabs were given up for one TetGen run.
  std::size_t delaunay_slabs = 1;
  std::size_t delaunay_merged_points = 0;
  std::size_t delaunay_fallbacks = 0;
  std::size_t initial_triangles = 0;  ///< of the first restricted Delaunay triangulation
  std::size_t triangles = 0;          ///< of the returned border
};

/// Remeshes dT with the boundary points of P. Deterministic at any thread count. Throws
/// GeometryError for an unusable boundary or point set (open surface, no or too few boundary
/// points, all coplanar) and when the border cannot be made manifold within max_repair_rounds.
RemeshResult remesh_boundary(const RemeshInput& input, const RemeshParams& params = {});

}  // namespace hexflow::kernels
