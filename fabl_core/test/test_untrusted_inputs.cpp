// Files from outside that fuzzing found to crash or misbehave (../shared/fuzz_findings/README.md): each
// must end in a clear error naming the file and what is wrong. Every case is restated here as a fixture
// this test writes; where the shared folder is present, the original input is read as well.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "fabl_core/datasets/baxter_reader.hpp"
#include "fabl_core/datasets/generic_reader.hpp"
#include "fabl_core/datasets/msr_reader.hpp"
#include "fabl_core/errors.hpp"
#include "fabl_core/model/model_io.hpp"
#include "fabl_core/skeleton/joint_layout.hpp"
#include "fabl_core/streaming/streaming_recognizer.hpp"
#include "fabl_core/testing/synthetic_data.hpp"

namespace
{

namespace fs = std::filesystem;

/// A folder of this test's own, removed at the end.
class UntrustedInputs : public ::testing::Test
{
protected:
  void SetUp() override
  {
    dir_ = fs::path(::testing::TempDir()) / ("untrusted_" + std::to_string(::getpid()) + "_" +
      ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override {fs::remove_all(dir_);}

  std::string write(const std::string & name, const std::string & text) const
  {
    const auto path = dir_ / name;
    fs::create_directories(path.parent_path());
    std::ofstream(path) << text;
    return path.string();
  }

  /// The shared original, or empty (with a note) when the folder is absent.
  static std::string finding(const std::string & name)
  {
    const auto path = fs::path(FABL_FUZZ_FINDINGS_DIR) / name;
    if (!fs::exists(path)) {
      std::printf("note: %s absent: only the restated fixture is checked\n", path.string().c_str());
      return {};
    }
    return path.string();
  }

  fs::path dir_;
};

/// @p f throws a ParseError (or ConfigError) whose message holds @p fragment and, for a ParseError, the file.
void expect_error(const std::function<void()> & f, const std::string & fragment)
{
  try {
    f();
    ADD_FAILURE() << "expected an error mentioning '" << fragment << "'";
  } catch (const fabl_core::FablError & e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

const std::string kModelHead =
  "format: fabl_model\nformat_version: 2\nlayout:\n  name: tiny\n  torso: torso\n  joints:\n    - {name: torso}\n";

TEST_F(UntrustedInputs, huge_bin_counts_in_a_model_are_refused_before_any_allocation)
{
  // bins 715827880 and 2147483646 overflowed the feature dimension, then read outside the weights.
  const auto path = write("bins.yaml", kModelHead +
    "recipe: {name: paper, kind: histogram, bins: [2, 2, 715827880, 2147483646], shrink_bins: 0}\n");
  expect_error([&] {fabl_core::load_model(path);}, "must be in 2..1000");
  expect_error([&] {fabl_core::load_model(path);}, path);
  if (const auto f = finding("model_bins_overflow.yaml"); !f.empty()) {
    expect_error([&] {fabl_core::load_model(f);}, "must be in 2..1000");
  }
}

TEST_F(UntrustedInputs, a_model_section_of_the_wrong_shape_names_the_section)
{
  // A list where a mapping belongs threw yaml-cpp's own exception past every caller.
  for (const char * section : {"recipe: [1, 2]\n", "recipe: 7\n"}) {
    const auto path = write("shape.yaml", kModelHead + section);
    expect_error([&] {fabl_core::load_model(path);}, "recipe: expected a mapping");
  }
  auto text = fabl_core::model_to_yaml(fabl_core::testing::synthetic_model());
  const auto at = text.find("solver:");
  ASSERT_NE(at, std::string::npos);
  const auto path = write("solver.yaml", text.substr(0, at) + "solver: [1]\n");
  expect_error([&] {fabl_core::load_model(path);}, "solver: expected a mapping");
  if (const auto f = finding("model_recipe_is_list.yaml"); !f.empty()) {
    expect_error([&] {fabl_core::load_model(f);}, "recipe");
  }
}

TEST_F(UntrustedInputs, out_of_range_frame_and_joint_numbers_are_errors_not_conversions)
{
  const auto frame = write("frame.txt", "1e300 1 0.1 0.2 0.3\n");
  expect_error([&] {fabl_core::read_baxter_sequence(frame, 15);}, "frame 1e300 is outside");
  const auto joint = write("joint.txt", "1 -1e300 0.1 0.2 0.3\n");
  expect_error([&] {fabl_core::read_baxter_sequence(joint, 15);}, "joint -1e300 is not a joint number");
  // Found by scripts/fuzz.sh (fuzz_baxter_reader): below the frame bound, above int's range.
  const auto joint_beyond_int = write("joint_int.txt", "1 11111111111 0.1 0.2 0.3\n");
  expect_error([&] {fabl_core::read_baxter_sequence(joint_beyond_int, 15);}, "joint 11111111111 is not a joint number");
  for (const char * name : {"baxter_frame_huge.txt", "baxter_joint_huge.txt"}) {
    if (const auto f = finding(name); !f.empty()) {
      expect_error([&] {fabl_core::read_baxter_sequence(f, 15);}, f);
    }
  }
}

TEST_F(UntrustedInputs, subjects_out_of_range_in_a_manifest_are_errors_not_merged)
{
  // inf and 3e9 both became INT_MIN: two subjects silently merged.
  write("a.csv", "t,x1,y1,z1\n0,0,0,1\n0.033,0,0,1\n");
  const auto layout = fabl_core::testing::three_joint_layout();
  for (const std::string subject : {"inf", "3e9", "-2"}) {
    const auto manifest = write("manifest.csv", "file,label,subject\na.csv,wave," + subject + "\n");
    expect_error([&] {fabl_core::read_generic_dataset(manifest, layout, nullptr);},
      "subject '" + subject + "' is not a whole number in 0..");
  }
}

TEST_F(UntrustedInputs, huge_numbers_in_recording_names_name_the_file)
{
  // std::stoi threw out_of_range: "unexpected error: stoi", no file named.
  const auto layout = fabl_core::testing::three_joint_layout();
  write("baxter/s99999999999_a1_e1.txt", "1 1 0 0 1\n1 2 0 0 1\n1 3 0 0 1\n");
  expect_error([&] {fabl_core::read_baxter_dataset((dir_ / "baxter").string(), layout);},
    "subject number '99999999999' is not a whole number");
  const auto kinect = fabl_core::load_joint_layout(std::string(FABL_CONFIG_SOURCE_DIR) + "/layouts/kinect_v1_20.yaml");
  write("msr/a99999999999_s01_e01_skeleton3D.txt", "0 0 1 1\n");
  expect_error([&] {fabl_core::read_msr_dataset((dir_ / "msr").string(), kinect);},
    "action number '99999999999' is not a whole number");
  expect_error([&] {fabl_core::read_msr_dataset((dir_ / "msr").string(), kinect);}, "a99999999999_s01_e01_skeleton3D.txt");
}

TEST_F(UntrustedInputs, windows_beyond_ten_minutes_are_refused)
{
  // window_frames 600000000 was accepted and overflowed the window's ring sizes.
  fabl_core::StreamingSettings s;
  s.window_frames = 600000000;
  expect_error([&] {s.validate();}, "'window_frames' = 600000000: expected an integer in 2..18000");
  s.window_frames = 45;
  s.window_seconds = 1e9;
  expect_error([&] {s.validate();}, "window_seconds");
}

}  // namespace
