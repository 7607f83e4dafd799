// Reader of the Baxter recordings: good files, and every malformed case names file and line.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "fabl_core/datasets/baxter_reader.hpp"
#include "fabl_core/errors.hpp"
#include "fabl_core/testing/synthetic_data.hpp"

namespace
{

namespace fs = std::filesystem;

class BaxterReader : public ::testing::Test
{
protected:
  void SetUp() override
  {
    dir_ = fs::path(::testing::TempDir()) / ("baxter_reader_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override {fs::remove_all(dir_);}

  std::string write(const std::string & name, const std::string & text)
  {
    const auto p = (dir_ / name).string();
    std::ofstream(p) << text;
    return p;
  }

  /// frames x 3 joints, joint j of frame f at (f, j, 0.5).
  static std::string recording(int frames, int joints = 3)
  {
    std::string s;
    for (int f = 1; f <= frames; ++f) {
      for (int j = 1; j <= joints; ++j) {
        s += std::to_string(f) + " " + std::to_string(j) + " " + std::to_string(f) + ".0 " + std::to_string(j) + " 0.5\n";
      }
    }
    return s;
  }

  /// Expects a ParseError whose message names the file and, if line > 0, that line.
  void expect_error(const std::string & path, std::size_t line, const std::string & fragment)
  {
    try {
      fabl_core::read_baxter_sequence(path, 3);
      FAIL() << "expected ParseError for " << path;
    } catch (const fabl_core::ParseError & e) {
      const std::string what = e.what();
      EXPECT_EQ(e.file(), path);
      EXPECT_EQ(e.line(), line) << what;
      EXPECT_NE(what.find(path), std::string::npos) << what;
      EXPECT_NE(what.find(fragment), std::string::npos) << what;
    }
  }

  fs::path dir_;
};

TEST_F(BaxterReader, reads_frames_joints_and_coordinates)
{
  const auto s = fabl_core::read_baxter_sequence(write("ok.txt", recording(4)), 3);
  ASSERT_EQ(s.frames(), 4);
  EXPECT_EQ(s.joint_count, 3);
  EXPECT_EQ(s.position(2, 1), Eigen::Vector3d(3.0, 2.0, 0.5));
  EXPECT_DOUBLE_EQ(s.timestamps[3], 3.0 / fabl_core::kBaxterFrameRate);
  EXPECT_NO_THROW(s.validate());
}

TEST_F(BaxterReader, truncated_line_names_the_line)
{
  auto text = recording(2);
  text.replace(text.find("2 2 2.0 2 0.5"), 13, "2 2 2.0 2");
  expect_error(write("trunc.txt", text), 5, "expected 5 fields");
}

TEST_F(BaxterReader, non_numeric_field_names_the_field)
{
  auto text = recording(2);
  text.replace(text.find("1 3 1.0 3 0.5"), 13, "1 3 1.0 x 0.5");
  expect_error(write("alpha.txt", text), 3, "y 'x' is not a number");
}

TEST_F(BaxterReader, nan_is_rejected)
{
  auto text = recording(2);
  text.replace(text.find("2 1 2.0 1 0.5"), 13, "2 1 nan 1 0.5");
  expect_error(write("nan.txt", text), 4, "not finite");
}

TEST_F(BaxterReader, wrong_joint_count_is_reported)
{
  // A recording with 4 joints per frame read as 3: joint 4 appears where joint 1 of the next frame belongs.
  expect_error(write("four.txt", recording(2, 4)), 4, "expected joint 1 of 3, found joint 4");
  // Two joints per frame: the third is missing.
  expect_error(write("two.txt", recording(2, 2)), 3, "expected joint 3 of 3, found joint 1");
}

TEST_F(BaxterReader, truncated_last_frame_is_reported)
{
  auto text = recording(2);
  text.erase(text.find("2 3 "));
  expect_error(write("short.txt", text), 5, "last frame is truncated");
}

TEST_F(BaxterReader, empty_and_missing_files_are_reported)
{
  expect_error(write("empty.txt", ""), 0, "no frames");
  expect_error(write("blank.txt", "\n  \n"), 0, "no frames");
  expect_error((dir_ / "absent.txt").string(), 0, "cannot open");
}

TEST_F(BaxterReader, frames_must_increase)
{
  auto text = recording(1) + recording(1);   // frame 1 twice
  expect_error(write("repeat.txt", text), 4, "does not follow");
}

TEST_F(BaxterReader, dataset_reads_subject_and_action_from_file_names)
{
  write("s1_a1_e1.txt", recording(3));
  write("s1_a2_e1.txt", recording(4));
  write("s2_a8_e3.txt", recording(5));
  write("notes.txt", "ignored");
  const auto layout = fabl_core::load_joint_layout(std::string(FABL_CONFIG_SOURCE_DIR) + "/layouts/openni15.yaml");
  auto three = fabl_core::testing::three_joint_layout();
  const auto ds = fabl_core::read_baxter_dataset(dir_.string(), three);
  ASSERT_EQ(ds.sequences.size(), 3u);
  EXPECT_EQ(ds.subjects(), (std::vector<int>{1, 2}));
  EXPECT_EQ(ds.sequences[2].label, 7);
  EXPECT_EQ(ds.sequences[2].subject, 2);
  EXPECT_EQ(ds.sequences[2].id, "s2_a8_e3");
  EXPECT_EQ(ds.class_names.size(), 8u);
  // The same files do not fit the 15-joint layout, and the error says which file.
  try {
    fabl_core::read_baxter_dataset(dir_.string(), layout);
    FAIL();
  } catch (const fabl_core::ParseError & e) {
    EXPECT_NE(std::string(e.what()).find("s1_a1_e1.txt"), std::string::npos) << e.what();
  }
}

TEST_F(BaxterReader, action_9_adds_the_idle_class)
{
  write("s1_a1_e1.txt", recording(3));
  write("s1_a9_e1.txt", recording(3));
  const auto ds = fabl_core::read_baxter_dataset(dir_.string(), fabl_core::testing::three_joint_layout());
  ASSERT_EQ(ds.class_names.size(), 9u);
  EXPECT_EQ(ds.class_names.back(), "idle");
  EXPECT_EQ(ds.sequences.back().label, 8);
}

TEST_F(BaxterReader, dataset_errors_for_missing_or_empty_directories)
{
  const auto three = fabl_core::testing::three_joint_layout();
  EXPECT_THROW(fabl_core::read_baxter_dataset((dir_ / "nope").string(), three), fabl_core::ParseError);
  EXPECT_THROW(fabl_core::read_baxter_dataset(dir_.string(), three), fabl_core::ParseError);
  write("s1_a10_e1.txt", recording(2));
  EXPECT_THROW(fabl_core::read_baxter_dataset(dir_.string(), three), fabl_core::ParseError);   // action 10
}

}  // namespace
