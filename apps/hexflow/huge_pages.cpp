#include "huge_pages.h"

#include <sys/auxv.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>

namespace hexflow::apps {

namespace {
// Set before the exec: the program runs at most twice, even where glibc drops GLIBC_TUNABLES
// (setuid or file-capability binaries: AT_SECURE).
constexpr const char* kExecMarker = "HEXFLOW_HUGE_PAGES_EXEC";
}  // namespace

std::optional<std::string> huge_page_tunables(const char* current, const char* opt_out, std::string_view thp_mode) {
  if (opt_out && std::string_view(opt_out) == "0") return std::nullopt;
  const std::string tunables = current ? current : "";
  // Already set (by the user, or by the exec before this one): never loop.
  if (tunables.find("glibc.malloc.hugetlb") != std::string::npos) return std::nullopt;
  if (thp_mode.find("[madvise]") == std::string_view::npos) return std::nullopt;
  constexpr std::string_view kTunable = "glibc.malloc.hugetlb=1";
  return tunables.empty() ? std::string(kTunable) : tunables + ":" + std::string(kTunable);
}

void reexec_with_huge_pages(char** argv) {
  if (std::getenv(kExecMarker) || getauxval(AT_SECURE)) return;
  // Valgrind preloads its core into the client; an exec would leave its control.
  if (const char* pre = std::getenv("LD_PRELOAD"); pre && std::string_view(pre).find("vgpreload") != std::string_view::npos)
    return;
  std::string mode;
  std::getline(std::ifstream("/sys/kernel/mm/transparent_hugepage/enabled"), mode);
  const char* current = std::getenv("GLIBC_TUNABLES");
  const std::string before = current ? current : "";
  const std::optional<std::string> value = huge_page_tunables(current, std::getenv("HEXFLOW_HUGE_PAGES"), mode);
  if (!value || setenv("GLIBC_TUNABLES", value->c_str(), 1) != 0) return;
  setenv(kExecMarker, "1", 1);
  execv("/proc/self/exe", argv);
  // Only reached if the exec failed (no /proc, say): go on as we are, and leave the children's
  // environment as it was.
  if (current)
    setenv("GLIBC_TUNABLES", before.c_str(), 1);
  else
    unsetenv("GLIBC_TUNABLES");
  unsetenv(kExecMarker);
}

}  // namespace hexflow::apps
