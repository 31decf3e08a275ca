#pragma once
// A fresh, empty folder for one fabric test's files (the process id keeps parallel ctest runs
// apart; the folder is emptied first so a rerun never reads an older run's files).
#include <unistd.h>

#include <filesystem>
#include <string>

namespace weft::testing {

inline std::filesystem::path fabric_temp_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() /
                 ("weft_fabric_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace weft::testing
