// A CAD-60 sequence file (171 values a line, END).
#include "fabl_core/datasets/cad60_reader.hpp"
#include "fabl_core/testing/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  const auto & path = fabl_fuzz::write_input(data, size);
  fabl_fuzz::expect_clear_error([&] {fabl_core::read_cad60_sequence(path);});
  return 0;
}
