// The version of fapbayes: the CMake project's, with the git commit when
// built from a checkout ("0.1.0 (git 1a2b3c4)"), as --version prints it and
// models and reports record it.
#pragma once

#include <string>

namespace fapbayes {

const char* Version();
// Today's date (UTC), ISO 8601, for provenance.
std::string Today();

}  // namespace fapbayes
