#pragma once
// Errors for bad user data. The message always names the file and the place
// (line, byte offset or JSON key path) so the CLI can print it as one line.
#include <stdexcept>
#include <string>

namespace fluorosim {

// Bad user input or an unrecoverable runtime failure; what() is one line.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// Builds "file: place: problem" (place may be empty).
std::string formatError(const std::string& file, const std::string& place, const std::string& problem);

[[noreturn]] void fail(const std::string& file, const std::string& place, const std::string& problem);

}  // namespace fluorosim
