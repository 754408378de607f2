/// detail: one registration function per subcommand (cmd_<name>.cpp), shared option helpers.
#pragma once
#include <CLI/CLI.hpp>

#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace hexflow::apps {

/// What every subcommand can take.
struct CommonOptions {
  int threads = 0;  ///< 0 = all cores
};

struct Streams {
  std::ostream& out;
  std::ostream& err;
};

/// A subcommand's action, run after parsing; returns the exit code.
using Action = std::function<int()>;

void add_threads_option(CLI::App& cmd, CommonOptions& common);

/// Refuses (UsageError) two of a command's outputs that name the same file, before any work:
/// one would replace the other. Each entry: what names it ("-o", "--report") and the path
/// (empty: not given).
void check_distinct_outputs(const std::vector<std::pair<std::string, std::filesystem::path>>& outputs);

Action add_info_command(CLI::App& app, CommonOptions& common, Streams io);
Action add_convert_command(CLI::App& app, CommonOptions& common, Streams io);
Action add_tetrahedralize_command(CLI::App& app, CommonOptions& common, Streams io);
Action add_gen_command(CLI::App& app, CommonOptions& common, Streams io);
Action add_frames_command(CLI::App& app, CommonOptions& common, Streams io);
Action add_points_command(CLI::App& app, CommonOptions& common, Streams io);
Action add_mesh_command(CLI::App& app, CommonOptions& common, Streams io);
Action add_recombine_command(CLI::App& app, CommonOptions& common, Streams io);
Action add_check_command(CLI::App& app, CommonOptions& common, Streams io);

}  // namespace hexflow::apps
