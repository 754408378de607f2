/// AtomicFile: writes go to a temporary file next to the target, renamed over it on commit(),
/// so an interrupted or failed write never leaves a half-written output and never destroys an
/// existing file.
#pragma once
#include <cstdio>
#include <filesystem>
#include <string_view>

#include "hexflow/engine/interrupt.h"

namespace hexflow::io {

class AtomicFile {
 public:
  /// Throws OutputError if the target exists and !overwrite, or the folder is not writable.
  AtomicFile(std::filesystem::path target, bool overwrite);
  ~AtomicFile();  ///< removes the temporary file unless committed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::FILE* handle() { return file_; }
  void write(std::string_view bytes);  ///< throws OutputError on a short write (disk full)
  void commit();                       ///< flush, close, rename; throws OutputError on failure
  const std::filesystem::path& target() const { return target_; }

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  std::FILE* file_ = nullptr;
  bool committed_ = false;
  InterruptCleanup cleanup_;  ///< the temporary goes on SIGINT too
};

/// Throws OutputError if path exists and !overwrite (checked before any heavy work starts).
void check_writable(const std::filesystem::path& path, bool overwrite);

}  // namespace hexflow::io
