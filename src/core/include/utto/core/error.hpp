#pragma once
// Exceptions for broken preconditions and bad input. Messages name the file (or option), the
// field and what was expected; only the app layer turns them into log lines and exit codes.

#include <stdexcept>
#include <string>

namespace utto::core {

/// Bad input data or a violated precondition. The message is complete and user-facing.
class Error : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

/// Bad input from a file: "<path>: <field>: <problem>".
class FileError : public Error {
  public:
    FileError(const std::string& path, const std::string& field, const std::string& problem)
        : Error(path + ": " + field + ": " + problem), path_(path) {}
    [[nodiscard]] const std::string& path() const { return path_; }

  private:
    std::string path_;
};

/// An invalid configuration value: "<field> = <value>: <bound>".
class ConfigError : public Error {
  public:
    using Error::Error;
};

}  // namespace utto::core
