#pragma once
// Errors Talus reports to a user. An InputError names the case-file key and line.

#include <stdexcept>
#include <string>

namespace talus::core {

// A problem with the user's input, found before anything runs.
class InputError : public std::runtime_error {
 public:
  InputError(std::string key, int line, const std::string& message)
      : std::runtime_error(message), key_(std::move(key)), line_(line) {}
  const std::string& key() const { return key_; }
  int line() const { return line_; }  // 0 when the input has no line (a --set override)

 private:
  std::string key_;
  int line_;
};

// A state the simulation cannot continue from (a non-finite force, a lost particle).
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace talus::core
