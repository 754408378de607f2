#include "datasets_dir.h"

#include <algorithm>
#include <cstdlib>

namespace hexflow::test {

std::optional<std::filesystem::path> shared_datasets_dir() {
  std::filesystem::path dir = HEXFLOW_SHARED_DATASETS;
  if (const char* env = std::getenv("HEXFLOW_DATASETS")) dir = env;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return std::nullopt;
  return dir;
}

std::vector<std::filesystem::path> shared_dataset_models() {
  std::vector<std::filesystem::path> models;
  if (auto dir = shared_datasets_dir()) {
    for (const auto& e : std::filesystem::directory_iterator(*dir))
      if (e.path().extension() == ".off") models.push_back(e.path());
  }
  std::sort(models.begin(), models.end());
  return models;
}

}  // namespace hexflow::test
