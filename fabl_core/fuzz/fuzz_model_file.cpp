// The model file (`fabl train`'s output, read by fabl_dds_node, `fabl eval --model`, the bridge).
#include <string>

#include "fabl_core/model/model_io.hpp"
#include "fabl_core/testing/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  const std::string text(reinterpret_cast<const char *>(data), size);
  fabl_fuzz::expect_clear_error([&] {fabl_core::parse_model(text, "fuzz.yaml");});
  return 0;
}
