// fabl_baxter_bridge's task file (steps, triggers, actions, waypoints checked against Baxter's limits).
#include "fabl_baxter_bridge/task.hpp"
#include "fabl_core/testing/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  const auto & path = fabl_fuzz::write_input(data, size, ".yaml");
  fabl_fuzz::expect_clear_error([&] {fabl_baxter_bridge::load_task(path);});
  return 0;
}
