/// What the hexflow-bench subcommands share: one timed pipeline run, its stage times in the
/// paper's columns, and writing a result file.
#pragma once
#include <array>
#include <filesystem>
#include <string>

#include "hexflow/graph/pipeline.h"
#include "hexflow/reports.h"

namespace hexflow::bench {

inline constexpr std::array<const char*, 8> kPaperColumns = {"tet_input", "frame_field", "curl_correction", "pgp",
                                                             "pointset",  "refine",      "tet2hex",         "total"};

/// The row's times in kPaperColumns order.
std::array<double, 8> paper_times(const apps::PaperRow& r);

/// The whole pipeline on `input` at hex edge `size` (<= 0: the average input edge) with at most
/// `threads` worker threads; `surface_edge` > 0 tetrahedralizes a surface input at that edge.
/// No output file is written: the timings are the method's.
graph::PipelineResult run_once(const std::filesystem::path& input, double size, int threads, double surface_edge = 0);

/// Writes `text` to `path` (nothing when path is empty) and says so on stdout.
void write_text(const std::string& path, const std::string& text);

}  // namespace hexflow::bench
