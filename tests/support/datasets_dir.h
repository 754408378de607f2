/// Where the public models of ../shared/datasets are; tests skip (GTEST_SKIP) when absent.
#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace hexflow::test {

/// $HEXFLOW_DATASETS if set, else <source>/../shared/datasets; nullopt if that folder is absent.
std::optional<std::filesystem::path> shared_datasets_dir();
/// The .off models of that folder, sorted by name (empty if absent).
std::vector<std::filesystem::path> shared_dataset_models();

}  // namespace hexflow::test
