// The exception types of forcenet. Everything the library throws derives from
// forcenet::Error, so an application can catch one type in main().
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace forcenet {

class Error : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

// Bad user input: a malformed file, an impossible option value, an invalid
// network. Applications report it in one line and exit with code 2.
class InputError : public Error {
public:
  using Error::Error;
};

// A problem at a known place in an input file. what() is "FILE:LINE: PROBLEM"
// (or "FILE: PROBLEM" when no line applies, line == 0).
class ParseError : public InputError {
public:
  ParseError(std::string file, std::size_t line, std::string problem)
      : InputError(format(file, line, problem)),
        file_(std::move(file)), line_(line), problem_(std::move(problem)) {}

  const std::string& file() const noexcept { return file_; }
  std::size_t line() const noexcept { return line_; }
  const std::string& problem() const noexcept { return problem_; }

private:
  static std::string format(const std::string& file, std::size_t line, const std::string& problem) {
    return line == 0 ? file + ": " + problem : file + ":" + std::to_string(line) + ": " + problem;
  }
  std::string file_;
  std::size_t line_;
  std::string problem_;
};

}  // namespace forcenet
