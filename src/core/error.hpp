// Errors of fapbayes.
//
// Bad input is an InputError that carries where it happened (a file, or a
// sample id when no file is involved), the 1-based line where there is one,
// and a message that says what was expected and what was found, e.g.
//   data/s01.pts:42: expected 2 numbers, found "12.5 abc"
// Library code throws; only the command-line front end catches and prints.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace fapbayes {

class InputError : public std::runtime_error {
 public:
  // line == 0 means "no line" (the error concerns the file as a whole).
  InputError(std::string where, std::size_t line, const std::string& message);
  InputError(std::string where, const std::string& message) : InputError(std::move(where), 0, message) {}

  const std::string& where() const { return where_; }
  std::size_t line() const { return line_; }
  const std::string& message() const { return message_; }

 private:
  std::string where_;
  std::size_t line_;
  std::string message_;
};

// A command line that does not make sense (exit status 2 in the CLI).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Quotes a piece of found input for an error message: at most max_chars
// characters, non-printable bytes escaped as \xNN, "..." when cut.
std::string Quote(std::string_view found, std::size_t max_chars = 40);

}  // namespace fapbayes
