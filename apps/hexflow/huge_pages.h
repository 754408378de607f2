/// Transparent huge pages for the heap: hexflow's stages stream through arrays of hundreds of
/// MB, and with 4 KiB pages the first touch of each page (a kernel fault) and the TLB misses
/// cost 5-10% of a run (bench/RESULTS.md, session 11).
#pragma once
#include <optional>
#include <string>
#include <string_view>

namespace hexflow::apps {

/// glibc backs malloc with huge pages only when asked before it starts
/// (GLIBC_TUNABLES=glibc.malloc.hugetlb=1, glibc 2.35+; older versions ignore it). Where the
/// kernel gives huge pages on request only (THP "madvise", Debian's default), this re-executes
/// the program once with the tunable added (HEXFLOW_HUGE_PAGES_EXEC=1 marks the second run, which
/// never execs again). It does nothing where the tunable is already set, where THP is "always" or
/// "never", where HEXFLOW_HUGE_PAGES=0, in a secure-execution (setuid/capability) process, under
/// valgrind, or if the re-exec fails. Processes the run would start inherit the tunable.
void reexec_with_huge_pages(char** argv);

/// The GLIBC_TUNABLES value to re-execute with, or nothing: `current` is GLIBC_TUNABLES (null if
/// unset), `opt_out` HEXFLOW_HUGE_PAGES, `thp_mode` the line of
/// /sys/kernel/mm/transparent_hugepage/enabled.
std::optional<std::string> huge_page_tunables(const char* current, const char* opt_out, std::string_view thp_mode);

}  // namespace hexflow::apps
