// The hex-dominant mesh and its statistics from the selected candidates; the one-call entry.
#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "hexflow/engine/errors.h"
#include "hexflow/engine/parallel.h"
#include "hexflow/engine/spatial_order.h"
#include "hexflow/kernels/recombine/recombine.h"
#include "hexflow/kernels/recombine/templates.h"

namespace hexflow::kernels {

RecombineResult assemble_hexdom(const TetMesh& mesh, std::span<const Candidate> sorted,
                                std::span<const std::uint8_t> selected) {
  HEXFLOW_ASSERT(sorted.size() == selected.size());
  RecombineResult r;
  RecombineStats& st = r.stats;
  st.hex_template_use.assign(templates(CellType::Hex).size(), 0);
  for (const Candidate& c : sorted) ++st.candidates[static_cast<int>(c.type)];
  std::vector<std::uint8_t> used(mesh.tets.size(), 0);
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    if (!selected[i]) continue;
    for (int k = 0; k < sorted[i].num_tets; ++k) {
      const TetId t = sorted[i].tets[static_cast<std::size_t>(k)];
      HEXFLOW_ASSERT(!used[t]);  // rule 1 keeps selected candidates disjoint
      used[t] = 1;
    }
  }
  // Each face sliver goes to the first selected candidate (in the order) that lists it; rule 1
  // guarantees it is no selected candidate's core tet.
  std::vector<double> hex_volumes;
  double sj_sum = 0, sj_sq = 0;
  st.sj_min = sorted.empty() ? 0.0 : 1.0;
  auto& m = r.mesh;
  m.points = mesh.points;
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    if (!selected[i]) continue;
    const Candidate& c = sorted[i];
    double vol = 0;
    for (int k = 0; k < c.num_tets; ++k) vol += mesh.volume(c.tets[static_cast<std::size_t>(k)]);
    int merged = 0;
    for (TetId s : c.slivers) {
      if (s == kInvalid || used[s]) continue;
      used[s] = 1;
      vol += mesh.volume(s);
      ++merged;
    }
    st.merged_slivers += static_cast<std::size_t>(merged);
    if (c.type == CellType::Hex) {
      Hex h;
      std::copy(c.corners.begin(), c.corners.begin() + 8, h.begin());
      m.hexes.push_back(h);
      hex_volumes.push_back(vol);
      ++st.hex_template_use[c.template_id];
      ++st.hex_slivers[static_cast<std::size_t>(merged)];
      const double sj = hex_scaled_jacobian(mesh.points, c.corners);
      sj_sum += sj;
      sj_sq += sj * sj;
      if (m.hexes.size() == 1 || sj < st.sj_min) st.sj_min = sj;
    } else if (c.type == CellType::Prism) {
      Prism p;
      std::copy(c.corners.begin(), c.corners.begin() + 6, p.begin());
      m.prisms.push_back(p);
    } else {
      Pyramid p;
      std::copy(c.corners.begin(), c.corners.begin() + 5, p.begin());
      m.pyramids.push_back(p);
    }
  }
  for (std::size_t t = 0; t < mesh.tets.size(); ++t)
    if (!used[t]) m.tets.push_back(mesh.tets[t]);
  st.cells = {m.tets.size(), m.hexes.size(), m.prisms.size(), m.pyramids.size()};
  const double total = total_volume(mesh);
  double hex_total = 0;
  for (double v : hex_volumes) hex_total += v;  // in selection order: deterministic
  const std::size_t nh = m.hexes.size();
  st.hnbr = m.num_cells() == 0 ? 0.0 : static_cast<double>(nh) / static_cast<double>(m.num_cells());
  st.hvol = total > 0 ? hex_total / total : 0.0;
  if (nh > 0) {
    st.sj_mean = sj_sum / static_cast<double>(nh);
    st.sj_stddev = std::sqrt(std::max(0.0, sj_sq / static_cast<double>(nh) - st.sj_mean * st.sj_mean));
  } else {
    st.sj_min = 0;
  }
  return r;
}

RecombineResult recombine(const TetMesh& mesh, const RecombineParams& params) {
  const TetAdjacency adj = build_tet_adjacency(mesh);
  const CandidateList cands = match_candidates(mesh, adj, params);
  const std::vector<index_t> rank = morton_vertex_rank(mesh);  // the selection's lanes follow it
  const std::vector<std::uint8_t> sel = select_parallel(mesh.num_vertices(), cands, rank);
  return assemble_hexdom(mesh, cands, sel);
}

}  // namespace hexflow::kernels
