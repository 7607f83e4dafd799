// A Baxter-data recording (`frame joint x y z` lines; the paper's data set, fabl_replay --format baxter).
#include "fabl_core/datasets/baxter_reader.hpp"
#include "fabl_core/testing/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  const auto & path = fabl_fuzz::write_input(data, size);
  fabl_fuzz::expect_clear_error([&] {fabl_core::read_baxter_sequence(path, 15);});
  return 0;
}
