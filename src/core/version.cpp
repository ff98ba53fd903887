#include "core/version.hpp"

#ifndef FAPBAYES_VERSION
#define FAPBAYES_VERSION "unknown"
#endif

namespace fapbayes {

const char* Version() { return FAPBAYES_VERSION; }

}  // namespace fapbayes
