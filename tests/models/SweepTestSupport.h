#pragma once
// File helpers shared by the sweep tests (test_sweep.cpp, test_sweep_mpi.cpp).

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace acausim::test_support {

/// A fresh folder `prefix_PID_name` under the test temporary directory: one per test
/// process, so that two test runs at once (a CI run beside a sanitizer run) never share a
/// sweep directory.
inline std::string freshTemporaryDir(const std::string& prefix, const std::string& name) {
  const std::filesystem::path p = std::filesystem::path(::testing::TempDir()) / (prefix + "_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(p);
  return p.string();
}

inline std::string readWholeFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Writes a sweep spec into dir (created) and returns its path.
inline std::string writeSweepSpec(const std::string& dir, const std::string& json) {
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/spec.input.json";
  std::ofstream(path) << json;
  return path;
}

}  // namespace acausim::test_support
