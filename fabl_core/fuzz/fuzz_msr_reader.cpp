// An MSR Action3D skeleton file (`x y c` ... 20 joints per frame; fabl_replay --format msr).
#include "fabl_core/datasets/msr_reader.hpp"
#include "fabl_core/testing/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  const auto & path = fabl_fuzz::write_input(data, size);
  fabl_fuzz::expect_clear_error([&] {fabl_core::read_msr_sequence(path);});
  return 0;
}
