// A shipped model's dataset probe (models/README.md): when a model is installed, its metrics file
// records a small call of the generator that made its training data (`probe.command`, e.g.
// "make_dataset --source sim --samples 2000 --noise 1 --seed 1": the data's first episodes) and
// the SHA-256 of what that call wrote. The tests run the same call with this tree's generator and
// compare: a simulator or generator change that alters the training data fails them in seconds.
#pragma once

#include <cstdlib>
#include <stdexcept>
#include <string>

#include <yaml-cpp/yaml.h>

namespace edwa::test {

// Runs `command` (its first word, the generator's name, replaced by `tool`, the path of this tree's
// build of it) with `extra` options and "--out DIR/probe"; returns the sidecar DIR/`sidecar`.
inline YAML::Node regenerateProbe(const std::string& tool, const std::string& command, const std::string& extra,
                                  const std::string& dir, const std::string& sidecar) {
  const std::size_t space = command.find(' ');
  const std::string name = command.substr(0, space);
  if (tool.size() < name.size() || tool.compare(tool.size() - name.size(), name.size(), name) != 0)
    throw std::runtime_error("probe command '" + command + "': expected it to call " + tool);
  if (std::system(("mkdir -p '" + dir + "'").c_str()) != 0) throw std::runtime_error("cannot create " + dir);
  const std::string cmd = tool + (space == std::string::npos ? "" : command.substr(space)) + extra + " --out '" +
                          dir + "/probe' 2> '" + dir + "/probe.log'";
  if (std::system(cmd.c_str()) != 0) throw std::runtime_error(cmd + ": failed, see " + dir + "/probe.log");
  return YAML::LoadFile(dir + "/" + sidecar);
}

}  // namespace edwa::test
