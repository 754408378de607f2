/// TempDir: a fresh folder under the system temp dir, removed with its content at scope exit.
#pragma once
#include <filesystem>
#include <string>

namespace hexflow::test {

class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

/// Writes bytes to a file (creating or replacing it).
void write_file(const std::filesystem::path& path, const std::string& bytes);
/// Reads a whole file.
std::string read_file(const std::filesystem::path& path);

}  // namespace hexflow::test
