// fabl_dds_node's parameter file (ROS 2's layout: `<node>: ros__parameters: {...}`), as --config and
// --params-file read it, and a `-p key:=value` override made of the same bytes.
#include <string>

#include "fabl_dds_node/node_config.hpp"
#include "fabl_core/testing/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  const auto & path = fabl_fuzz::write_input(data, size, ".yaml");
  fabl_fuzz::expect_clear_error([&] {fabl_dds_node::load_node_config(path).validate();});
  const std::string assignment(reinterpret_cast<const char *>(data), size);
  fabl_fuzz::expect_clear_error([&] {
      fabl_dds_node::NodeConfig c;
      fabl_dds_node::apply_override(c, assignment);
    });
  return 0;
}
