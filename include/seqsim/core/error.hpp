#pragma once
/// \file
/// Typed exceptions thrown at seqsim's boundaries: input files, options, numerics.

#include <cstddef>
#include <stdexcept>
#include <string>

namespace seqsim {

/// Base of every exception seqsim throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A bad input file: the message names the file, the line when known, and what is wrong.
class InputError : public Error {
 public:
  InputError(std::string path, std::size_t line, const std::string& what);
  const std::string& path() const { return path_; }
  /// 1-based line number, 0 when the problem is not tied to one line.
  std::size_t line() const { return line_; }

 private:
  std::string path_;
  std::size_t line_;
};

/// A bad option or parameter value given by the user.
class OptionError : public Error {
 public:
  using Error::Error;
};

/// A computation that cannot give a meaningful result on its input (empty surface, ...).
class NumericalError : public Error {
 public:
  using Error::Error;
};

/// Failure to write an output file.
class OutputError : public Error {
 public:
  using Error::Error;
};

}  // namespace seqsim
