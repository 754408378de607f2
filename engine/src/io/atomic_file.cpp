#include "hexflow/engine/io/atomic_file.h"

#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <system_error>

#include "hexflow/engine/errors.h"

namespace hexflow::io {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const fs::path& target, std::string_view what, int err) {
  throw OutputError(fmt::format("{}: {}: {}", target.string(), what, std::strerror(err)));
}

[[noreturn]] void fail_exists(const fs::path& target) {
  throw OutputError(fmt::format("{}: already exists (use --force to overwrite)", target.string()));
}

// The folder the target goes in; "" means the current one.
fs::path folder_of(const fs::path& target) {
  fs::path dir = target.parent_path();
  return dir.empty() ? fs::path(".") : dir;
}

}  // namespace

void check_writable(const fs::path& path, bool overwrite) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (fs::is_directory(st)) throw OutputError(fmt::format("{}: is a folder", path.string()));
  if (fs::exists(st) && !overwrite) fail_exists(path);
  const fs::path dir = folder_of(path);
  if (!fs::is_directory(dir, ec)) fail(path, "cannot create file", ENOENT);
  if (::access(dir.c_str(), W_OK | X_OK) != 0) fail(path, "cannot create file", errno);
}

AtomicFile::AtomicFile(fs::path target, bool overwrite) : target_(std::move(target)) {
  std::error_code ec;
  const fs::file_status st = fs::status(target_, ec);
  if (fs::is_directory(st)) throw OutputError(fmt::format("{}: is a folder", target_.string()));
  if (fs::exists(st) && !overwrite) fail_exists(target_);

  // The temporary sits in the target's folder so that the final rename stays on one file
  // system (and is therefore atomic); pid and counter keep concurrent writers apart.
  static std::atomic<unsigned> counter{0};
  const std::string name = fmt::format(".{}.tmp-{}-{}", target_.filename().string(), ::getpid(), counter++);
  temp_ = target_.parent_path() / name;
  file_ = std::fopen(temp_.c_str(), "wbx");  // "x": never reuse a file that is already there
  if (!file_) fail(target_, "cannot create file", errno);
  cleanup_ = InterruptCleanup(temp_);
  // Large buffer: writers hand over ~1 MiB chunks, and fwrite then goes straight through.
  std::setvbuf(file_, nullptr, _IOFBF, std::size_t{1} << 20);
}

AtomicFile::~AtomicFile() {
  if (file_) std::fclose(file_);
  if (!committed_ && !temp_.empty()) {
    std::error_code ec;
    fs::remove(temp_, ec);
  }
}

void AtomicFile::write(std::string_view bytes) {
  if (!file_) throw OutputError(fmt::format("{}: write after commit", target_.string()));
  if (bytes.empty()) return;
  errno = 0;
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size())
    fail(target_, "write failed", errno ? errno : EIO);
}

void AtomicFile::commit() {
  if (!file_) throw OutputError(fmt::format("{}: commit without an open file", target_.string()));
  errno = 0;
  const bool flushed = std::fflush(file_) == 0 && std::ferror(file_) == 0;
  int err = errno;
  // fclose releases the stream even when it fails, so the handle is gone either way.
  const bool closed = std::fclose(file_) == 0;
  if (!closed && flushed) err = errno;
  file_ = nullptr;
  if (!flushed || !closed) fail(target_, "write failed", err ? err : EIO);
  std::error_code ec;
  fs::rename(temp_, target_, ec);
  if (ec) fail(target_, "cannot replace file", ec.value());
  committed_ = true;
}

}  // namespace hexflow::io
