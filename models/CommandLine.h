#pragma once
// The `acausim` command: list, describe, run. Kept out of main() so tests can call it.

#include <ostream>
#include <string>
#include <vector>

namespace acausim::models {

/// args[0] is the program name. Returns the exit status.
int runCommandLine(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace acausim::models
