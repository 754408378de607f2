// SIGINT / SIGTERM leave no temporary behind and touch no output (issue 10).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "hexflow/datasets/catalog.h"
#include "hexflow/datasets/model_tets.h"
#include "hexflow/engine/hexdom_mesh.h"
#include "hexflow/engine/interrupt.h"
#include "hexflow/engine/io/mesh_io.h"
#include "support/temp_dir.h"

namespace hexflow {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> files_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(Interrupt, CleanupGuardsRegisterAndRelease) {
  const int before = registered_interrupt_files();
  {
    InterruptCleanup a("/tmp/hexflow-test-a");
    EXPECT_EQ(registered_interrupt_files(), before + 1);
    InterruptCleanup b = std::move(a);  // moves the registration, does not duplicate it
    EXPECT_EQ(registered_interrupt_files(), before + 1);
    InterruptCleanup none;
    EXPECT_EQ(registered_interrupt_files(), before + 1);
  }
  EXPECT_EQ(registered_interrupt_files(), before);
}

TEST(Interrupt, HandlerDeletesRegisteredFilesAndExits130) {
  test::TempDir dir;
  const fs::path temp = dir / ".out.mesh.tmp-1";
  test::write_file(temp, "half a mesh");
  const InterruptCleanup guard(temp);  // registered before the fork: the child allocates nothing
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    install_interrupt_handlers();
    ::raise(SIGINT);
    ::_exit(1);  // not reached
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_FALSE(fs::exists(temp));
}

// The real command, stopped in the middle of a run that takes seconds: exit 130, the folder
// holds exactly what it held before (no output, no temporary), the existing output untouched.
TEST(Interrupt, MeshCommandStopsCleanly) {
  test::TempDir dir;
  datasets::ModelTetsParams p;
  p.target_tets = 60000;  // a 20 k-tet run now ends in ~2 s at 1 thread, too close to the signal
  io::write_volume(dir / "in.mesh", to_hexdom(datasets::make_model_tets("engine_block", p).mesh), {});
  test::write_file(dir / "out.mesh", "the user's file");
  const auto before = files_in(dir.path());
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string in = (dir / "in.mesh").string(), out = (dir / "out.mesh").string();
    ::execl(HEXFLOW_BIN, "hexflow", "mesh", in.c_str(), "-o", out.c_str(), "--force", "--threads", "1", "--quiet",
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // the run takes ~6 s at 1 thread (Release)
  ASSERT_EQ(::kill(pid, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 130) << "finished before the interrupt? (exit " << WEXITSTATUS(status) << ")";
  EXPECT_EQ(files_in(dir.path()), before);
  EXPECT_EQ(test::read_file(dir / "out.mesh"), "the user's file");
}

}  // namespace
}  // namespace hexflow
