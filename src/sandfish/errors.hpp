#pragma once
// Typed errors thrown by the library. The library never calls exit(); main()
// maps each type to an exit code (see src/main.cpp and docs/cli.md).
#include <stdexcept>
#include <string>

namespace sandfish {

// Where a scene value came from: a file position or a command-line override.
struct SourceMark {
  std::string file;  // path, or "--set" for command-line overrides
  int line = 0;      // 1-based; 0 when unknown
  int column = 0;    // 1-based; 0 when unknown
  std::string str() const {
    if (line <= 0) return file;
    return file + ":" + std::to_string(line) + ":" + std::to_string(column);
  }
};

// A scene file or override is invalid. what() is "file:line:col: key: message".
class SceneError : public std::runtime_error {
 public:
  SceneError(const SourceMark& mark, const std::string& key, const std::string& message)
      : std::runtime_error(mark.str() + ": " + (key.empty() ? "" : key + ": ") + message),
        mark_(mark),
        key_(key),
        message_(message) {}
  const SourceMark& mark() const { return mark_; }
  const std::string& key() const { return key_; }
  const std::string& message() const { return message_; }

 private:
  SourceMark mark_;
  std::string key_;
  std::string message_;
};

// The simulation became (or would become) numerically unstable.
class InstabilityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reading or writing a file failed.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Command-line usage error.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The run was interrupted by a signal (Ctrl-C); results were closed as partial.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace sandfish
