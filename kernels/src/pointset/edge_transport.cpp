#include "hexflow/kernels/pointset/edge_transport.h"

#include <oneapi/tbb/parallel_for.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "hexflow/engine/errors.h"
#include "hexflow/engine/parallel.h"

namespace hexflow::kernels {

using Range = oneapi::tbb::blocked_range<std::size_t>;

void check_frames(const FrameInput& frames, std::span<const Vec3> points) {
  const std::size_t num_vertices = points.size();
  if (frames.rotation.size() != num_vertices || frames.size.size() != num_vertices)
    throw GeometryError("frame field has " + std::to_string(frames.rotation.size()) + " rotations and " +
                        std::to_string(frames.size.size()) + " sizes for " + std::to_string(num_vertices) +
                        " vertices");
  // Named by position too: the pipeline's mesh is renumbered, its vertex ids are not the file's.
  auto vertex = [&](std::size_t v) {
    char at[96];
    std::snprintf(at, sizeof at, " at (%g, %g, %g)", points[v].x(), points[v].y(), points[v].z());
    return "vertex " + std::to_string(v) + at;
  };
  for (std::size_t v = 0; v < num_vertices; ++v) {
    if (!(std::isfinite(frames.size[v]) && frames.size[v] > 0))
      throw GeometryError("frame size of " + vertex(v) + " is " + std::to_string(frames.size[v]) +
                          " (must be positive and finite)");
    if (!frames.rotation[v].allFinite()) throw GeometryError("frame rotation of " + vertex(v) + " is not finite");
  }
}

EdgeTransport compute_edge_transport(std::span<const Vec3> points, const MeshEdges& edges, const FrameInput& frames) {
  EdgeTransport out;
  out.rotation.resize(edges.edges.size());
  out.gradient.resize(edges.edges.size());
  oneapi::tbb::parallel_for(Range(0, edges.edges.size(), kGrainCheap), [&](const Range& r) {
    for (std::size_t e = r.begin(); e != r.end(); ++e) {
      const auto [i, j] = edges.edges[e];
      const Eigen::Matrix3d& qi = frames.rotation[i];
      const Eigen::Matrix3d& qj = frames.rotation[j];
      const CubeRotation rij = closest_cube_rotation(qi.transpose() * qj);
      const Vec3 dx = points[j] - points[i];
      // B^-1 = Q^T / h for B = h Q.
      const Vec3 gi = qi.transpose() * dx / frames.size[i];
      const Vec3 gj = qj.transpose() * dx / frames.size[j];
      out.rotation[e] = rij;
      out.gradient[e] = 0.5 * (gi + rij.apply(gj));
    }
  });
  return out;
}

}  // namespace hexflow::kernels
