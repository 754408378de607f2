// Runs the hexflow command line in-process (for tests that link hexflow_cli).
#pragma once
#include <sstream>
#include <string>
#include <vector>

#include "hexflow/cli.h"

namespace hexflow::test {

struct CliRun {
  int code;
  std::string out, err;
};

/// hexflow ARGS..., with stdout and stderr captured.
inline CliRun run_hexflow(std::vector<std::string> args) {
  args.insert(args.begin(), "hexflow");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  const int code = apps::run_cli(static_cast<int>(argv.size()), argv.data(), out, err);
  return {code, out.str(), err.str()};
}

}  // namespace hexflow::test
