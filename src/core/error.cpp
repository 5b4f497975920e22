#include "seqsim/core/error.hpp"

namespace seqsim {
namespace {
std::string located(const std::string& path, std::size_t line, const std::string& what) {
  if (line == 0) return path + ": " + what;
  return path + ":" + std::to_string(line) + ": " + what;
}
}  // namespace

InputError::InputError(std::string path, std::size_t line, const std::string& what)
    : Error(located(path, line, what)), path_(std::move(path)), line_(line) {}

}  // namespace seqsim
