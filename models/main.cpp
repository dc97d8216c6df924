#include <iostream>

#include "models/CommandLine.h"

int main(int argc, char** argv) {
  return acausim::models::runCommandLine(std::vector<std::string>(argv, argv + argc), std::cout, std::cerr);
}
