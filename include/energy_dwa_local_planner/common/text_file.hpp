// writeTextFile: writes a whole text file (a report, a sidecar) and checks that it was written.
#pragma once

#include <string>

namespace edwa {

// Writes `text` to `path`, replacing the file. Throws InvalidInput naming `what` and the path when
// the file cannot be opened or the write does not complete (missing folder, disk full).
void writeTextFile(const std::string& path, const std::string& text, const std::string& what);

}  // namespace edwa
