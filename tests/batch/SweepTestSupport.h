#pragma once
// File helpers shared by the sweep tests (test_sweep.cpp, test_sweep_mpi.cpp).

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/TestFiles.h"

namespace acausim::test_support {

/// A fresh folder `prefix_PID_name` under the test temporary directory: one per test
/// process, so that two test runs at once (a CI run beside a sanitizer run) never share a
/// sweep directory.
inline std::string freshTemporaryDir(const std::string& prefix, const std::string& name) {
  const std::filesystem::path p = std::filesystem::path(::testing::TempDir()) / (prefix + "_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(p);
  return p.string();
}

/// Writes a sweep spec into dir (created) and returns its path.
inline std::string writeSweepSpec(const std::string& dir, const std::string& json) {
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/spec.input.json";
  std::ofstream(path) << json;
  return path;
}

/// Rows of cells of a CSV text (RFC 4180 quoting: "a,b" and "" inside quotes).
inline std::vector<std::vector<std::string>> parseCsv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string cell;
  bool quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') cell += '"', ++i;
      else if (c == '"') quoted = false;
      else cell += c;
    } else if (c == '"') quoted = true;
    else if (c == ',') row.push_back(cell), cell.clear();
    else if (c == '\n') row.push_back(cell), cell.clear(), rows.push_back(row), row.clear();
    else cell += c;
  }
  return rows;
}

}  // namespace acausim::test_support
