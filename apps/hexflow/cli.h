/// The `hexflow` command line: subcommands, their options, and the one-line error policy.
#pragma once
#include <ostream>

namespace hexflow::apps {

/// Runs `hexflow` with argv; prints results to `out`, diagnostics to `err`. Returns the exit
/// code: 0 success, 1 bad input or failed output, 2 bad usage, 3 internal error.
int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace hexflow::apps
