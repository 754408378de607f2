#include "cli.h"

#include <fmt/format.h>
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/task_arena.h>
#include <oneapi/tbb/info.h>

#include <map>
#include <memory>

#include "commands.h"
#include "hexflow/engine/errors.h"

namespace hexflow::apps {

void add_threads_option(CLI::App& cmd, CommonOptions& common) {
  cmd.add_option("--threads", common.threads, "Worker threads (default: all cores); results do not depend on it")
      ->check(CLI::Range(1, 4096));
}

namespace {
// An error is one line, whatever its text holds (a file name may have a line break in it).
std::string one_line(std::string_view text) {
  std::string out;
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') out += "\\n";
    else if (c == '\r') out += "\\r";
    else if (u < 0x20 || u == 0x7f) out += fmt::format("\\x{:02x}", u);
    else out += c;
  }
  return out;
}
}  // namespace

void check_distinct_outputs(const std::vector<std::pair<std::string, std::filesystem::path>>& outputs) {
  std::vector<std::pair<std::string, std::filesystem::path>> seen;
  for (const auto& [what, path] : outputs) {
    if (path.empty()) continue;
    std::error_code ec;
    std::filesystem::path p = std::filesystem::weakly_canonical(path, ec);
    if (ec) p = std::filesystem::absolute(path, ec).lexically_normal();
    for (const auto& [other, q] : seen)
      if (p == q) throw UsageError(other + " and " + what + " name the same file: " + path.string());
    seen.emplace_back(what, p);
  }
}

int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  CLI::App app{"hexflow: hexahedral-dominant meshing of solids (Sokolov, Ray, Untereiner, Levy 2016)", "hexflow"};
  app.set_version_flag("--version", std::string("hexflow ") + HEXFLOW_VERSION);
  app.require_subcommand(1);
  CommonOptions common;
  add_threads_option(app, common);
  // -q on every command without a quiet flag of its own: what it reports on stdout is dropped.
  std::ostream maybe_quiet(out.rdbuf());
  bool quiet = false;
  const Streams io{maybe_quiet, err};
  std::map<const CLI::App*, Action> actions;
  auto reg = [&](Action (*add)(CLI::App&, CommonOptions&, Streams)) {
    const std::size_t before = app.get_subcommands({}).size();
    Action a = add(app, common, io);
    CLI::App* sub = app.get_subcommands({}).at(before);
    if (!sub->get_option_no_throw("--quiet")) sub->add_flag("-q,--quiet", quiet, "Print nothing but errors");
    actions[sub] = std::move(a);
  };
  reg(add_mesh_command);
  reg(add_info_command);
  reg(add_convert_command);
  reg(add_tetrahedralize_command);
  reg(add_frames_command);
  reg(add_points_command);
  reg(add_gen_command);
  reg(add_recombine_command);
  reg(add_check_command);

  // CLI11 reports a mistyped subcommand as "a subcommand is required": name it instead.
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--threads") {
      ++i;
      continue;
    }
    if (arg.starts_with("-")) continue;
    std::string names;
    bool known = false;
    for (const auto* sub : app.get_subcommands({})) {
      names += (names.empty() ? "" : ", ") + sub->get_name();
      known = known || sub->get_name() == arg;
    }
    if (!known) {
      err << "hexflow: error: unknown subcommand '" << one_line(arg) << "' (expected one of " << names << ")\n";
      return 2;
    }
    break;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    out << app.help();  // delegates to the selected subcommand
    return 0;
  } catch (const CLI::CallForAllHelp&) {
    out << app.help("", CLI::AppFormatMode::All);
    return 0;
  } catch (const CLI::CallForVersion&) {
    out << app.version() << "\n";
    return 0;
  } catch (const CLI::ParseError& e) {
    err << "hexflow: error: " << one_line(e.what()) << " (see 'hexflow --help')\n";
    return 2;
  }
  if (quiet) maybe_quiet.rdbuf(nullptr);  // writes then do nothing

  try {
    std::unique_ptr<oneapi::tbb::global_control> limit;
    if (common.threads > 0) {
      limit = std::make_unique<oneapi::tbb::global_control>(oneapi::tbb::global_control::max_allowed_parallelism,
                                                            static_cast<std::size_t>(common.threads));
      // An arena of exactly N slots: more threads than cores really splits the work N ways
      // (the default arena would stay at the core count), fewer really limits it.
      oneapi::tbb::task_arena arena(common.threads);
      for (const CLI::App* sub : app.get_subcommands()) return arena.execute([&] { return actions.at(sub)(); });
      return 2;
    }
    for (const CLI::App* sub : app.get_subcommands()) return actions.at(sub)();
    return 2;
  } catch (const UsageError& e) {
    err << "hexflow: error: " << one_line(e.what()) << "\n";
    return 2;
  } catch (const InternalError& e) {
    err << "hexflow: " << one_line(e.what()) << "\n";
    return 3;
  } catch (const Error& e) {
    err << "hexflow: error: " << one_line(e.what()) << "\n";
    return 1;
  } catch (const std::bad_alloc&) {
    err << "hexflow: error: out of memory\n";
    return 1;
  } catch (const std::exception& e) {
    err << "hexflow: internal error: " << one_line(e.what()) << "\n";
    return 3;
  }
}

}  // namespace hexflow::apps
