#pragma once
// A bad input: which file, where in it (1-based line and column, from
// yaml-cpp's 0-based Mark), and what was expected. Formatted like a compiler
// diagnostic, `FILE:LINE:COL: error: MESSAGE`, so editors can jump to it. The
// CLI prints it to stderr and exits with status 2, having written nothing.
#include <stdexcept>
#include <string>

namespace whipple::study {

class InputError : public std::runtime_error {
 public:
  // line and column are 1-based; 0 means "unknown" (the file as a whole).
  InputError(std::string file, int line, int column, std::string message);

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  int column() const { return column_; }
  const std::string& message() const { return message_; }
  // `FILE:LINE:COL: error: MESSAGE` (also what()).
  const std::string& formatted() const { return formatted_; }

 private:
  std::string file_;
  int line_, column_;
  std::string message_, formatted_;
};

std::string format_input_error(const std::string& file, int line, int column,
                               const std::string& message);

}  // namespace whipple::study
