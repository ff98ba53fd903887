// Where the files fapbayes ships (models, the mean face, its modules) are
// found, so that an installed binary does not depend on the source tree it
// was built from.
//
// Installed layout (cmake --install, prefix P): P/bin/fapbayes,
// P/lib/fapbayes/ (the codec and video modules), P/share/fapbayes/models/
// and P/share/fapbayes/data/. A build-tree binary finds the source tree's
// models/ and data/, whose paths are compiled in.
#pragma once

#include <string>

namespace fapbayes {

// The folder of the running executable (from /proc/self/exe); empty when unknown.
std::string ExecutableDirectory();

// A shipped file: `relative` ("models/ckplus.json", "data/neutral-face.csv")
// under the executable's ../share/fapbayes when it is there (an installed
// binary), else under `source_tree` (the compiled-in source folder that
// holds models/ and data/). The path is returned whether or not it exists:
// its reader names it in the error.
std::string ShippedFile(const std::string& relative, const std::string& source_tree);

}  // namespace fapbayes
