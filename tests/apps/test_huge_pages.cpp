// The CLI's re-exec with glibc's huge-page tunable: the rules, and the real binary's environment.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <iterator>
#include <string_view>
#include <thread>
#include <vector>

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

// A 60 k-tet model (~6 s of `hexflow mesh` at 1 thread), written once for all tests.
const test::TempDir& input_dir() {
  static const test::TempDir dir;
  static const bool written = [] {
    datasets::ModelTetsParams p;
    p.target_tets = 60000;
    io::write_volume(dir / "in.mesh", to_hexdom(datasets::make_model_tets("engine_block", p).mesh), {});
    return true;
  }();
  (void)written;
  return dir;
}

// `hexflow mesh` of it with this environment minus the variables the re-exec reads, plus
// `extra`; prepared before the fork, which then only execs.
pid_t spawn_mesh(const test::TempDir& dir, const std::vector<std::string>& extra) {
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e) {
    const std::string_view v(*e);
    if (!v.starts_with("GLIBC_TUNABLES=") && !v.starts_with("HEXFLOW_HUGE_PAGES")) env.emplace_back(v);
  }
  env.insert(env.end(), extra.begin(), extra.end());
  std::vector<char*> envp;
  for (std::string& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);
  const std::string in = (input_dir() / "in.mesh").string(), out = (dir / "out.mesh").string();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execle(HEXFLOW_BIN, "hexflow", "mesh", in.c_str(), "-o", out.c_str(), "--threads", "1", "--quiet",
             static_cast<char*>(nullptr), envp.data());
    ::_exit(127);
  }
  return pid;
}

// Interrupted well into the run (its handlers installed): exit 130 as for any run.
void interrupt_and_reap(pid_t pid) {
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ::kill(pid, SIGINT);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 130);
}

bool thp_on_request() {
  std::string mode;
  std::getline(std::ifstream("/sys/kernel/mm/transparent_hugepage/enabled"), mode);
  return mode.find("[madvise]") != std::string::npos;
}

// The running binary's own environment carries the tunable and the marker (the exec kept its
// pid), and the run goes on normally.
TEST(HugePages, TheBinaryRunsReexecutedWithTheTunable) {
  if (!thp_on_request()) GTEST_SKIP() << "THP is not in madvise mode here";
  test::TempDir dir;
  const pid_t pid = spawn_mesh(dir, {});
  ASSERT_GT(pid, 0);
  bool seen = false;
  for (int i = 0; i < 500 && !seen; ++i) {
    const std::string env = environment_of(pid);
    seen = env.find(std::string("GLIBC_TUNABLES=glibc.malloc.hugetlb=1") + '\0') != std::string::npos &&
           env.find(std::string("HEXFLOW_HUGE_PAGES_EXEC=1") + '\0') != std::string::npos;
    if (!seen) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_TRUE(seen);
  interrupt_and_reap(pid);
}

// The marker of a second run (or the opt-out) stops any exec: the environment stays as given.
TEST(HugePages, NoExecAfterTheMarkerOrTheOptOut) {
  if (!thp_on_request()) GTEST_SKIP() << "THP is not in madvise mode here";
  for (const char* var : {"HEXFLOW_HUGE_PAGES_EXEC=1", "HEXFLOW_HUGE_PAGES=0"}) {
    test::TempDir dir;
    const pid_t pid = spawn_mesh(dir, {var});
    ASSERT_GT(pid, 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(500));  // exec'd long since
    EXPECT_EQ(environment_of(pid).find("GLIBC_TUNABLES="), std::string::npos) << var;
    ::kill(pid, SIGKILL);  // the clean exit is the test above's
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  }
}

}  // namespace
}  // namespace hexflow
