/// Interrupted runs leave nothing behind: temporary files register here, and the SIGINT /
/// SIGTERM handler (installed by the command-line front end) deletes them before the process
/// ends. The final outputs are only ever created by renaming a complete temporary, so after an
/// interrupt a target is either untouched or complete, and no temporary remains.
#pragma once
#include <filesystem>

namespace hexflow {

/// Registers `path` for deletion on interrupt while the guard lives (a moved-from or default
/// guard registers nothing). At most kMaxInterruptFiles at once; beyond that the file is not
/// registered (it is still removed by its owner on every normal or exceptional exit).
class InterruptCleanup {
 public:
  InterruptCleanup() = default;
  explicit InterruptCleanup(const std::filesystem::path& path);
  ~InterruptCleanup();
  InterruptCleanup(InterruptCleanup&& other) noexcept : slot_(other.slot_) { other.slot_ = -1; }
  InterruptCleanup& operator=(InterruptCleanup&& other) noexcept;
  InterruptCleanup(const InterruptCleanup&) = delete;
  InterruptCleanup& operator=(const InterruptCleanup&) = delete;

 private:
  int slot_ = -1;
};
inline constexpr int kMaxInterruptFiles = 64;

/// SIGINT and SIGTERM: delete every registered file, write one line naming the signal to
/// stderr, exit with 128 + signal (130 for Ctrl-C). Async-signal-safe: unlink, write, _exit.
void install_interrupt_handlers();

/// Paths currently registered (for tests).
int registered_interrupt_files();

}  // namespace hexflow
