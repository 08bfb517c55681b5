#include "study/input/input_error.h"

namespace whipple::study {

std::string format_input_error(const std::string& file, int line, int column,
                               const std::string& message) {
  std::string out = file.empty() ? std::string("<input>") : file;
  if (line > 0) {
    out += ':' + std::to_string(line);
    if (column > 0) out += ':' + std::to_string(column);
  }
  return out + ": error: " + message;
}

InputError::InputError(std::string file, int line, int column, std::string message)
    : std::runtime_error(format_input_error(file, line, column, message)),
      file_(std::move(file)), line_(line), column_(column), message_(std::move(message)),
      formatted_(format_input_error(file_, line_, column_, message_)) {}

}  // namespace whipple::study
