// A manifest of the generic format (`file,label,subject[,layout]`). The files it names are resolved next to
// it; one of them, `a.csv`, exists (written once), so rows that name it are read through.
#include <fstream>

#include "fabl_core/datasets/generic_reader.hpp"
#include "fabl_core/skeleton/joint_layout.hpp"
#include "fabl_core/testing/fuzz_support.hpp"

namespace
{

fabl_core::JointLayout three_joints()
{
  return fabl_core::parse_joint_layout(
    "name: three_joints\ntorso: torso\njoints:\n  - {name: torso}\n  - {name: hand, parent: torso}\n"
    "  - {name: foot, parent: torso}\n", "three_joints.yaml");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  static const fabl_core::JointLayout layout = three_joints();
  const auto & path = fabl_fuzz::write_input(data, size, ".manifest.csv");
  static const bool sequence_written = [] {
      std::ofstream(fabl_fuzz::input_dir() + "/a.csv") << "t,x1,y1,z1,x2,y2,z2,x3,y3,z3\n0,0,0,0,0.1,0.2,0.3,0,0,-1\n"
        "0.033,0,0,0,0.1,0.25,0.3,0,0,-1\n";
      return true;
    }();
  (void)sequence_written;
  fabl_fuzz::expect_clear_error([&] {
      fabl_core::read_generic_dataset(path, layout, [](const std::string & name) -> fabl_core::JointLayout {
          if (name == "three_joints") {return layout;}
          throw fabl_core::ConfigError("unknown layout '" + name + "'");
        });
    });
  return 0;
}
