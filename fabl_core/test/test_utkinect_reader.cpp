// UTKinect-Action3D reader: segments by frame number, irregular and repeated frame numbers, the NaN
// segment skipped with a message, malformed labels and recordings named by file and line. The data set's
// own files are not used: the fixtures are written here.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "fabl_core/datasets/utkinect_reader.hpp"
#include "fabl_core/errors.hpp"
#include "fabl_core/skeleton/joint_layout.hpp"

namespace
{

namespace fs = std::filesystem;

fabl_core::JointLayout sdk_layout()
{
  return fabl_core::load_joint_layout(std::string(FABL_CONFIG_SOURCE_DIR) + "/layouts/kinect_sdk_20.yaml");
}

/// A line `frame x1 y1 z1 ... x20 y20 z20`, joint j at (frame/100 + j, j, 2).
std::string line(int frame)
{
  std::string s = std::to_string(frame);
  for (int j = 0; j < 20; ++j) {s += " " + std::to_string(frame / 100.0 + j) + " " + std::to_string(j) + " 2.0";}
  return s + "\n";
}

class UtkinectReader : public ::testing::Test
{
protected:
  void SetUp() override
  {
    dir_ = fs::path(::testing::TempDir()) / ("utkinect_reader_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // Frame numbers as the camera gives them: gaps, and 104 twice.
    std::string rec;
    for (int f : {100, 101, 103, 104, 104, 110, 111, 112, 120, 121, 130}) {rec += line(f);}
    write("joints_s01_e01.txt", rec);
    write("joints_s02_e01.txt", line(5) + line(6) + line(7));
  }
  void TearDown() override {fs::remove_all(dir_);}
  void write(const std::string & name, const std::string & text) {std::ofstream(dir_ / name) << text;}
  std::string error_of(const std::string & labels)
  {
    write("actionLabel.txt", labels);
    try {
      fabl_core::read_utkinect_dataset(dir_.string(), sdk_layout());
    } catch (const fabl_core::FablError & e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

}  // namespace

TEST_F(UtkinectReader, segments_are_the_frames_inside_each_labelled_range_timed_by_frame_number)
{
  write("actionLabel.txt", "s01_e01\nwalk: 100 104\nsitDown: 110 121\ncarry: NaN NaN\nclapHands: 122 125\n"
    "s02_e01\npush: 5 7\n");
  std::vector<std::string> skipped;
  const auto ds = fabl_core::read_utkinect_dataset(dir_.string(), sdk_layout(), "", &skipped);
  EXPECT_EQ(ds.name, "utkinect");
  EXPECT_EQ(ds.class_names.size(), 10u);
  EXPECT_EQ(ds.layout.name, "kinect_sdk_20");
  ASSERT_EQ(ds.sequences.size(), 3u);
  const auto & walk = ds.sequences[0];
  EXPECT_EQ(walk.id, "s01_e01_walk");
  EXPECT_EQ(walk.label, 0);
  EXPECT_EQ(walk.subject, 1);
  ASSERT_EQ(walk.skeleton.frames(), 4);   // 100, 101, 103, 104 (the repeated 104 once)
  EXPECT_DOUBLE_EQ(walk.skeleton.timestamps[2], 103 / 30.0);
  EXPECT_DOUBLE_EQ(walk.skeleton.positions(2, 3 * 5), 1.03 + 5);   // joint 5's x of frame 103
  EXPECT_EQ(ds.sequences[1].skeleton.frames(), 5);   // 110, 111, 112, 120, 121
  EXPECT_EQ(ds.sequences[1].label, 1);
  EXPECT_EQ(ds.sequences[2].subject, 2);
  EXPECT_EQ(ds.sequences[2].label, 6);
  ASSERT_EQ(skipped.size(), 2u);
  EXPECT_NE(skipped[0].find("s01_e01_carry: its frame range is NaN"), std::string::npos) << skipped[0];
  EXPECT_NE(skipped[1].find("s01_e01_clapHands: no recorded frame in 122..125"), std::string::npos) << skipped[1];
}

TEST_F(UtkinectReader, a_repeated_frame_number_is_dropped_and_counted)
{
  std::vector<int> frames;
  int repeated = 0;
  const auto s = fabl_core::read_utkinect_recording((dir_ / "joints_s01_e01.txt").string(), frames, &repeated);
  EXPECT_EQ(repeated, 1);
  EXPECT_EQ(s.frames(), 10);
  EXPECT_EQ(frames, (std::vector<int>{100, 101, 103, 104, 110, 111, 112, 120, 121, 130}));
}

TEST_F(UtkinectReader, bad_labels_and_recordings_name_the_file_and_line)
{
  EXPECT_NE(error_of("s01_e01\ndance: 100 104\n").find("actionLabel.txt:2: unknown action 'dance'"), std::string::npos);
  EXPECT_NE(error_of("walk: 100 104\n").find(":1: an action before any 'sSS_eEE' line"), std::string::npos);
  EXPECT_NE(error_of("s01_e01\nwalk: 104 100\n").find(":2: start 104 after end 100"), std::string::npos);
  EXPECT_NE(error_of("s01_e01\nwalk 100 104\n").find(":2: expected 'sSS_eEE' or 'action: start end'"), std::string::npos);
  EXPECT_NE(error_of("s03_e01\nwalk: 1 2\n").find("joints_s03_e01.txt is missing"), std::string::npos);
  write("joints_s02_e01.txt", line(5) + "6 1 2 3\n");
  EXPECT_NE(error_of("s02_e01\npush: 5 7\n").find("joints_s02_e01.txt:2: expected 61 fields"), std::string::npos);
  write("joints_s02_e01.txt", line(9) + line(5));
  EXPECT_NE(error_of("s02_e01\npush: 5 7\n").find("joints_s02_e01.txt:2: frame 5 comes after frame 9"), std::string::npos);
  auto nan_line = line(5);
  nan_line.replace(nan_line.find(' ') + 1, 8, "nan     ");
  write("joints_s02_e01.txt", nan_line);
  EXPECT_NE(error_of("s02_e01\npush: 5 7\n").find("joints_s02_e01.txt:1: coordinate is not finite"), std::string::npos);
  try {
    fabl_core::read_utkinect_dataset((dir_ / "nowhere").string(), sdk_layout());
    FAIL();
  } catch (const fabl_core::FablError & e) {
    EXPECT_NE(std::string(e.what()).find("not a directory"), std::string::npos);
  }
}

TEST_F(UtkinectReader, the_sdk_layout_maps_by_name_onto_msr_s_and_openni_s)
{
  const auto sdk = sdk_layout();
  const auto msr = fabl_core::load_joint_layout(std::string(FABL_CONFIG_SOURCE_DIR) + "/layouts/kinect_v1_20.yaml");
  const auto m = fabl_core::layout_mapping(sdk, msr);
  for (int j = 0; j < msr.size(); ++j) {
    ASSERT_EQ(m[static_cast<std::size_t>(j)].size(), 1u);
    EXPECT_EQ(sdk.joints[static_cast<std::size_t>(m[static_cast<std::size_t>(j)][0])].name, msr.joints[static_cast<std::size_t>(j)].name);
  }
  const auto openni = fabl_core::load_joint_layout(std::string(FABL_CONFIG_SOURCE_DIR) + "/layouts/openni15.yaml");
  EXPECT_EQ(fabl_core::layout_mapping(sdk, openni).size(), 15u);
}
