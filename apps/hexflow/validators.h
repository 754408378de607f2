/// detail: option checks for real numbers that also refuse NaN and infinity (CLI11's ranges let
/// "nan" through, since every comparison with it is false) and print short messages.
#pragma once
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace hexflow::apps {

inline bool parse_finite(const std::string& s, double& v) {
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return !s.empty() && end == s.c_str() + s.size() && std::isfinite(v);
}

/// A finite number > 0.
inline CLI::Validator positive_number() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        double v = 0;
        return parse_finite(s, v) && v > 0 ? std::string() : "must be a positive number, not '" + s + "'";
      },
      "POSITIVE");
}

/// A bound as people write it: 1e-06, 0.5, 10 (std::to_string gives 0.000001 and 300 digits for 1e300).
inline std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

/// A finite number in [lo, hi].
inline CLI::Validator number_in(double lo, double hi) {
  const std::string range = "[" + short_number(lo) + ", " + short_number(hi) + "]";
  return CLI::Validator(
      [range, lo, hi](std::string& s) -> std::string {
        double v = 0;
        if (parse_finite(s, v) && v >= lo && v <= hi) return {};
        return "must be a number in " + range + ", not '" + s + "'";
      },
      range);
}

/// --curl-tolerance of `mesh` and `points`.
inline void add_curl_tolerance_option(CLI::App& cmd, double& value) {
  cmd.add_option("--curl-tolerance", value,
                 "Relative residual of the curl-correction solve (default 5e-4; 1e-3 takes 20% fewer "
                 "iterations for a hex ratio about 0.2 points lower, see bench/RESULTS.md)")
      ->check(number_in(1e-12, 0.5));
}

/// --curl-solver of `mesh` and `points`: sets `cgmn` (false: CGLS).
inline void add_curl_solver_option(CLI::App& cmd, bool& cgmn) {
  cmd.add_option_function<std::string>(
         "--curl-solver", [&cgmn](const std::string& s) { cgmn = s == "cgmn"; },
         "Curl-correction solver, both for the minimum-norm correction: cgmn (default: CG on symmetric "
         "Kaczmarz sweeps) or cgls (CG on the normal equations; ~3x the iterations)")
      ->check(CLI::IsMember({"cgmn", "cgls"}));
}

/// --pgp-solver of `mesh` and `points`: sets `multigrid`.
inline void add_pgp_solver_option(CLI::App& cmd, bool& multigrid) {
  cmd.add_option_function<std::string>(
         "--pgp-solver", [&multigrid](const std::string& s) { multigrid = s == "multigrid"; },
         "Preconditioner of PGP's CG: multigrid (default: aggregation multigrid of the connection "
         "Laplacian) or jacobi (the diagonal; ~5x the iterations at 1 M tets)")
      ->check(CLI::IsMember({"multigrid", "jacobi"}));
}

}  // namespace hexflow::apps
