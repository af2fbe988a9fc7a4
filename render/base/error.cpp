#include "render/base/error.h"

namespace fluorosim {

std::string formatError(const std::string& file, const std::string& place, const std::string& problem) {
  std::string out;
  if (!file.empty()) out += file + ": ";
  if (!place.empty()) out += place + ": ";
  out += problem;
  return out;
}

void fail(const std::string& file, const std::string& place, const std::string& problem) {
  throw Error(formatError(file, place, problem));
}

}  // namespace fluorosim
