#include "hexflow/kernels/pointset/param_singularities.h"

#include <oneapi/tbb/parallel_for.h>

#include "hexflow/engine/parallel.h"

namespace hexflow::kernels {

using Range = oneapi::tbb::blocked_range<std::size_t>;

std::vector<std::uint8_t> ff_singular_triangles(const MeshTriangles& tris, const std::vector<CubeRotation>& rotation) {
  std::vector<std::uint8_t> out(tris.num_triangles());
  oneapi::tbb::parallel_for(Range(0, out.size(), kGrainCheap), [&](const Range& r) {
    for (std::size_t t = r.begin(); t != r.end(); ++t) {
      const auto& e = tris.edges[t];  // ij, jk, ik
      out[t] = turns_around(rotation[e[0]], rotation[e[1]], rotation[e[2]].inverse()) ? 1 : 0;
    }
  });
  return out;
}

std::vector<std::uint8_t> pgp_singular_triangles(const MeshTriangles& tris, const std::vector<CubeRotation>& rotation,
                                                 const std::vector<IVec3>& translation,
                                                 const std::vector<std::uint8_t>& ff_singular) {
  std::vector<std::uint8_t> out(tris.num_triangles());
  oneapi::tbb::parallel_for(Range(0, out.size(), kGrainCheap), [&](const Range& r) {
    for (std::size_t t = r.begin(); t != r.end(); ++t) {
      if (ff_singular[t]) {
        out[t] = 0;
        continue;
      }
      const auto& e = tris.edges[t];
      const IVec3 jk = rotation[e[0]].apply(translation[e[1]]);
      const IVec3& ij = translation[e[0]];
      const IVec3& ik = translation[e[2]];
      out[t] = (ij[0] + jk[0] != ik[0] || ij[1] + jk[1] != ik[1] || ij[2] + jk[2] != ik[2]) ? 1 : 0;
    }
  });
  return out;
}

std::vector<std::uint8_t> singular_facet_mask(const MeshTriangles& tris, std::size_t num_tets,
                                              const std::vector<std::uint8_t>& singular) {
  std::vector<std::uint8_t> mask(num_tets);
  oneapi::tbb::parallel_for(Range(0, num_tets, kGrainCheap), [&](const Range& r) {
    for (std::size_t t = r.begin(); t != r.end(); ++t) {
      std::uint8_t m = 0;
      for (unsigned lf = 0; lf < 4; ++lf)
        if (singular[tris.of_facet[4 * t + lf]]) m |= static_cast<std::uint8_t>(1u << lf);
      mask[t] = m;
    }
  });
  return mask;
}

}  // namespace hexflow::kernels
