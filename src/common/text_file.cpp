#include "energy_dwa_local_planner/common/text_file.hpp"

#include <fstream>

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa {

void writeTextFile(const std::string& path, const std::string& text, const std::string& what) {
  std::ofstream out(path, std::ios::trunc);
  if (!out) throw InvalidInput(what, "'" + path + "'", "a path in a writable folder");
  out << text;
  out.flush();
  if (!out) throw InvalidInput(what, "'" + path + "'", "a completed write (disk full?)");
}

}  // namespace edwa
