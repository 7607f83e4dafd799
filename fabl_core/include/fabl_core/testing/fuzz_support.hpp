#pragma once
// What every libFuzzer target of this workspace shares: the input as a file (most parsers read paths),
// and the rule it checks. An input may be rejected only with the library's own error (fabl_core::FablError,
// which names the file and line or the key); any other exception escaping, a crash, a leak, undefined
// behaviour, a stack overflow, more than the fuzzer's -rss_limit_mb or -timeout is a finding.

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include "fabl_core/errors.hpp"

namespace fabl_fuzz
{

/// A folder of this process's own for the input files, removed at exit. In /dev/shm when it exists: the
/// fuzzer rewrites the input thousands of times a second.
inline const std::string & input_dir()
{
  // Never destroyed: the exit handler that removes the folder runs after static destructors would.
  static const std::string * dir = [] {
      auto * d = new std::string(std::string(access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp") + "/fabl_fuzz_" +
        std::to_string(getpid()));
      std::filesystem::create_directories(*d);
      std::atexit([] {std::error_code ec; std::filesystem::remove_all(input_dir(), ec);});
      return d;
    }();
  return *dir;
}

inline const std::string & write_input(const std::uint8_t * data, std::size_t size, const char * suffix = ".txt")
{
  static const std::string path = input_dir() + "/input" + suffix;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char *>(data), static_cast<std::streamsize>(size));
  return path;
}

/// Runs @p parse; a FablError is the expected answer to bad input, anything else aborts (a finding).
template<typename Parse>
void expect_clear_error(Parse parse)
{
  try {
    parse();
  } catch (const fabl_core::FablError &) {
  } catch (const std::exception & e) {
    std::fprintf(stderr, "fuzz: an exception other than FablError escaped: %s\n", e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "fuzz: a non-standard exception escaped\n");
    std::abort();
  }
}

}  // namespace fabl_fuzz
