// A joint layout file (config/layouts/*.yaml, or a user's own).
#include <string>

#include "fabl_core/skeleton/joint_layout.hpp"
#include "fabl_core/testing/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  const std::string text(reinterpret_cast<const char *>(data), size);
  fabl_fuzz::expect_clear_error([&] {fabl_core::parse_joint_layout(text, "fuzz.yaml");});
  return 0;
}
