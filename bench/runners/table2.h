/// `hexflow-bench table2`: the paper's Table II (PGP3D on 49 industrial parts and scans, input
/// tet count, output #vert, Hnbr, Hvol, scaled Jacobian, total time) beside our run of each row.
///
/// Most of its parts are not available, so each row is meshed on an input of its size: the
/// model itself where the datasets folder holds it (david, skull; cochon is pig.off there, see
/// its README), else a catalog CAD part (the CSG parts in turn, in row order), tetrahedralized
/// to the row's input tet count, then meshed to the row's output vertex count (hex edge
/// h = cbrt(volume / #vert), as for Table I). The times per input tet compare; a stand-in's Hnbr
/// and Hvol describe the stand-in, not the paper's part. The tet-count search accepts a miss of
/// up to 50% (the row prints the count it got); where a part cannot get that close (the gear's
/// count jumps with the size above its largest voxel), the engine block stands in.
#pragma once
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "paper_tables.h"

namespace hexflow::bench {

struct Table2Input {
  std::string row;             ///< the paper's model name
  std::size_t input_tets = 0;  ///< the paper's input tet count
  double vert = 0;             ///< the paper's output vertex count
  bool from_datasets = false;  ///< the model's own surface (a datasets file), else a catalog stand-in
  std::string model;           ///< the datasets file's path, or the catalog part's name
  std::string slug;            ///< file-name form of the row (cached input meshes)
  PaperRow paper;              ///< the row as published
};

/// One input per row of `rows`, in order. Throws InputError on a row without input_tets or vert.
std::vector<Table2Input> plan_table2(const std::vector<PaperRow>& rows, const std::filesystem::path& datasets);

struct Table2Options {
  std::filesystem::path datasets, table;
  /// Where the generated input meshes go. Empty: a temporary folder, removed at the end; given:
  /// kept, and an input already there (same row, same tet count) is reused.
  std::filesystem::path work;
  std::vector<std::string> only;  ///< rows to run (all when empty)
  std::size_t max_tets = 0;       ///< > 0: skip rows with more input tets
  std::string csv, svg;
};

/// Runs the rows; 0 when every row that ran meshed, 1 when one failed (the others still run).
int run_table2(const Table2Options& options);

}  // namespace hexflow::bench
