#pragma once
// A file's whole content, for the tests that check what a command or writer put on disk
// ("" when the file cannot be read: the test's own comparison then fails).

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace acausim::test_support {

inline std::string readWholeFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace acausim::test_support
