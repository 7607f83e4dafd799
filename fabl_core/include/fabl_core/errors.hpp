#pragma once
/// @file errors.hpp
/// Typed exceptions thrown by fabl_core. Tools catch them in main(), print one line and exit non-zero;
/// nodes count and drop the input that caused them.

#include <stdexcept>
#include <string>

namespace fabl_core
{

/// Base of every error fabl_core throws on purpose.
class FablError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// A file could not be read or is malformed. The message names the file and, where known, the line.
class ParseError : public FablError
{
public:
  ParseError(const std::string & file, std::size_t line, const std::string & what)
  : FablError(file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + what),
    file_(file), line_(line)
  {}
  const std::string & file() const noexcept {return file_;}
  /// 1-based line number, 0 when the error concerns the whole file.
  std::size_t line() const noexcept {return line_;}

private:
  std::string file_;
  std::size_t line_;
};

/// A setting is out of range or inconsistent. The message names the setting and the value.
class ConfigError : public FablError
{
public:
  using FablError::FablError;
};

/// Data handed to an algorithm do not fit it (shapes, NaN, empty sequences, unknown classes).
class InvalidInput : public FablError
{
public:
  using FablError::FablError;
};

}  // namespace fabl_core
