// The CLI's re-exec with glibc's huge-page tunable: the rules, and the real binary's environment.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <iterator>
#include <thread>

#include "hexflow/datasets/catalog.h"
#include "hexflow/datasets/model_tets.h"
#include "hexflow/engine/hexdom_mesh.h"
#include "hexflow/engine/io/mesh_io.h"
#include "hexflow/huge_pages.h"
#include "support/temp_dir.h"

namespace hexflow {
namespace {

using apps::huge_page_tunables;

TEST(HugePages, TunableAddedOnlyWhereTheKernelWaitsToBeAsked) {
  const char* madvise = "always [madvise] never";
  EXPECT_EQ(huge_page_tunables(nullptr, nullptr, madvise), "glibc.malloc.hugetlb=1");
  EXPECT_EQ(huge_page_tunables("glibc.malloc.arena_max=2", nullptr, madvise),
            "glibc.malloc.arena_max=2:glibc.malloc.hugetlb=1");
  EXPECT_EQ(huge_page_tunables("", "1", madvise), "glibc.malloc.hugetlb=1");
  // Already set (by the user, or by the first exec): never again, so no loop.
  EXPECT_FALSE(huge_page_tunables("glibc.malloc.hugetlb=0", nullptr, madvise));
  EXPECT_FALSE(huge_page_tunables("glibc.malloc.hugetlb=1", nullptr, madvise));
  EXPECT_FALSE(huge_page_tunables(nullptr, "0", madvise));  // the opt-out
  EXPECT_FALSE(huge_page_tunables(nullptr, nullptr, "[always] madvise never"));
  EXPECT_FALSE(huge_page_tunables(nullptr, nullptr, "always madvise [never]"));
  EXPECT_FALSE(huge_page_tunables(nullptr, nullptr, ""));  // no THP in this kernel
}

std::string environment_of(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/environ", std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

// The running binary's own environment carries the tunable (the exec kept its pid) and the
// run goes on normally: here it is interrupted, exit 130 as for any run.
TEST(HugePages, TheBinaryRunsReexecutedWithTheTunable) {
  std::string mode;
  std::getline(std::ifstream("/sys/kernel/mm/transparent_hugepage/enabled"), mode);
  if (mode.find("[madvise]") == std::string::npos) GTEST_SKIP() << "THP mode here: '" << mode << "'";
  test::TempDir dir;
  datasets::ModelTetsParams p;
  p.target_tets = 60000;
  io::write_volume(dir / "in.mesh", to_hexdom(datasets::make_model_tets("engine_block", p).mesh), {});
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::unsetenv("GLIBC_TUNABLES");
    ::unsetenv("HEXFLOW_HUGE_PAGES");
    const std::string in = (dir / "in.mesh").string(), out = (dir / "out.mesh").string();
    ::execl(HEXFLOW_BIN, "hexflow", "mesh", in.c_str(), "-o", out.c_str(), "--threads", "1", "--quiet",
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  bool seen = false;
  for (int i = 0; i < 500 && !seen; ++i) {
    seen = environment_of(pid).find(std::string("GLIBC_TUNABLES=glibc.malloc.hugetlb=1") + '\0') != std::string::npos;
    if (!seen) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  // Well into the run (its handlers installed, ~6 s in all at 1 thread) before the interrupt.
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ::kill(pid, SIGINT);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(seen);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 130);
}

}  // namespace
}  // namespace hexflow
