#include "core/version.hpp"

#include <ctime>

#ifndef FAPBAYES_VERSION
#define FAPBAYES_VERSION "unknown"
#endif

namespace fapbayes {

const char* Version() { return FAPBAYES_VERSION; }

std::string Today() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buf[16];
  std::strftime(buf, sizeof buf, "%Y-%m-%d", &utc);
  return buf;
}

}  // namespace fapbayes
