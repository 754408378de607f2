/// Shared by the libFuzzer targets: the input bytes as a scratch file (the readers take paths),
/// the properties every successful read must have, and the rule that only hexflow::Error may
/// escape (an InternalError, any other exception or a sanitizer report is a finding).
#pragma once
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string_view>

#include "hexflow/engine/io/mesh_io.h"

namespace hexflow::fuzz {

/// `name` in this process's scratch folder (removed at exit), holding `bytes`.
std::filesystem::path scratch_file(const std::string& name, std::string_view bytes);

/// Aborts (a libFuzzer crash with the input saved) with `what` unless `cond`.
void require(bool cond, const char* what);

/// Every index in range, every coordinate finite: what a reader promises when it returns.
void check_read(const io::VolumeFile& file);
void check_read(const TriSurface& surface);

/// Runs f; a hexflow::Error other than InternalError is an accepted outcome (bad input, cleanly
/// refused), an InternalError aborts, anything else propagates (libFuzzer reports it).
template <class F>
void run_expecting_clean(F&& f);

void report_internal_error(const char* what);

}  // namespace hexflow::fuzz

#include "hexflow/engine/errors.h"

template <class F>
void hexflow::fuzz::run_expecting_clean(F&& f) {
  try {
    f();
  } catch (const InternalError& e) {
    report_internal_error(e.what());
  } catch (const Error&) {
  }
}
