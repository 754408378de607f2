// Test meshes with known recombinations: grids of cubes cut by random decompositions.
#pragma once
#include <cstdint>
#include <random>

#include "hexflow/engine/tet_mesh.h"

namespace hexflow::test {

struct RandomGridOptions {
  index_t n = 3;                 ///< n x n x n cubes
  double sliver_probability = 0; ///< per interior face: flip one side's diagonal and glue a flat tet
  double perturbation = 0;       ///< random vertex displacement, in cube edges (no slivers then)
  std::uint32_t seed = 1;
};

/// Each cube takes a random labelled hex decomposition (of the 182) agreeing with the face
/// diagonals its earlier neighbours fixed, so the grid is conforming. Tets keep the template
/// orientation (positive in the ideal cube).
TetMesh make_random_decomposition_grid(const RandomGridOptions& options);

/// The points of the ideal hex / prism / pyramid, with labelled tets of `dec` permuted by `sym`
/// and the vertex ids shuffled by `shuffle` (vertex label l gets id shuffle[l]).
TetMesh make_single_cell(int cell_type, std::size_t template_index, const std::uint8_t* sym,
                         const std::uint8_t* shuffle, double perturbation, std::mt19937& rng);

}  // namespace hexflow::test
