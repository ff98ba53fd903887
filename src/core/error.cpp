#include "core/error.hpp"

#include <cstdio>

namespace fapbayes {

namespace {
std::string Format(const std::string& where, std::size_t line, const std::string& message) {
  std::string out = where;
  if (line > 0) out += ":" + std::to_string(line);
  return out + ": " + message;
}
}  // namespace

InputError::InputError(std::string where, std::size_t line, const std::string& message)
    : std::runtime_error(Format(where, line, message)), where_(std::move(where)), line_(line), message_(message) {}

std::string Quote(std::string_view found, std::size_t max_chars) {
  std::string out = "\"";
  std::size_t shown = 0;
  for (char c : found) {
    if (shown == max_chars) {
      out += "...";
      break;
    }
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u < 0x7f && c != '"' && c != '\\') {
      out += c;
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", u);
      out += buf;
    }
    ++shown;
  }
  return out + "\"";
}

}  // namespace fapbayes
