// A sequence file of the generic format (CSV `t,x_1,y_1,z_1,...`, optional header); 3 joints. Inputs of
// odd length are read with NaN frames dropped, the others with NaN refused, so both paths are fuzzed.
#include "fabl_core/datasets/generic_reader.hpp"
#include "fabl_core/skeleton/joint_layout.hpp"
#include "fabl_core/testing/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  static const fabl_core::JointLayout layout = fabl_core::parse_joint_layout(
    "name: three_joints\ntorso: torso\njoints:\n  - {name: torso}\n  - {name: hand, parent: torso}\n"
    "  - {name: foot, parent: torso}\n", "three_joints.yaml");
  const auto & path = fabl_fuzz::write_input(data, size, ".csv");
  fabl_core::GenericReadOptions options;
  options.drop_nan_frames = size % 2 == 1;
  fabl_fuzz::expect_clear_error([&] {fabl_core::read_generic_sequence(path, layout, options);});
  return 0;
}
