// A sequence file of the generic format (CSV `t,x_1,y_1,z_1,...`); 3 joints.
#include "fabl_core/datasets/generic_reader.hpp"
#include "fabl_core/testing/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  const auto & path = fabl_fuzz::write_input(data, size, ".csv");
  fabl_fuzz::expect_clear_error([&] {fabl_core::read_generic_sequence(path, 3);});
  return 0;
}
