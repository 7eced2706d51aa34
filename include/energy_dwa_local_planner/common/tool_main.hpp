// runTool: the main() of the command-line tools. Runs `run`, and turns an InvalidInput (a bad
// argument or file; its message names the field, the value and what was expected) into
// "<name>: <message>" on stderr and exit code 2.
#pragma once

#include <iostream>

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa {

inline int runTool(const char* name, int (*run)(int, char**), int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const InvalidInput& err) {
    std::cerr << name << ": " << err.what() << "\n";
    return 2;
  }
}

}  // namespace edwa
