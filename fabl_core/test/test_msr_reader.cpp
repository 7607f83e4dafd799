// MSR Action3D reader: frames of 20 joints, all-zero frames and files, malformed lines.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "fabl_core/errors.hpp"
#include "fabl_core/skeleton/joint_layout.hpp"
#include "fabl_core/datasets/msr_reader.hpp"

namespace
{

namespace fs = std::filesystem;

std::string frames(int n, double value)
{
  std::string s;
  for (int f = 0; f < n; ++f) {
    for (int j = 0; j < 20; ++j) {s += std::to_string(value + j) + " 0.5 2.5 1.0\n";}
  }
  return s;
}

class MsrReader : public ::testing::Test
{
protected:
  void SetUp() override
  {
    dir_ = fs::path(::testing::TempDir()) / ("msr_reader_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override {fs::remove_all(dir_);}
  std::string write(const std::string & name, const std::string & text)
  {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  fs::path dir_;
};

TEST_F(MsrReader, drops_all_zero_frames)
{
  std::string zero;
  for (int j = 0; j < 20; ++j) {zero += "0 0 0 0\n";}
  const auto t = fabl_core::read_msr_sequence(write("b.txt", frames(2, 0.1) + zero + frames(1, 0.2)));
  EXPECT_EQ(t.frames(), 3);
  EXPECT_EQ(t.joint_count, 20);
  EXPECT_DOUBLE_EQ(t.position(2, 3).x(), 3.2);   // the third kept frame is the last one written
}

TEST_F(MsrReader, malformed_files_name_file_and_line)
{
  auto text = frames(1, 0.1);
  text.replace(text.find("0.5"), 3, "abc");
  try {
    fabl_core::read_msr_sequence(write("c.txt", text));
    FAIL();
  } catch (const fabl_core::ParseError & e) {
    EXPECT_EQ(e.line(), 1u);
    EXPECT_NE(std::string(e.what()).find("c.txt"), std::string::npos);
  }
  EXPECT_THROW(fabl_core::read_msr_sequence(write("d.txt", frames(1, 0.1) + "1 2 3 4\n")), fabl_core::ParseError);   // truncated
  EXPECT_THROW(fabl_core::read_msr_sequence(write("e.txt", "1 2 3\n")), fabl_core::ParseError);
  EXPECT_THROW(fabl_core::read_msr_sequence((dir_ / "none.txt").string()), fabl_core::ParseError);
}

TEST_F(MsrReader, dataset_reads_labels_subjects_and_skips_empty_recordings)
{
  std::string zero;
  for (int j = 0; j < 20; ++j) {zero += "0 0 0 0\n";}
  write("a01_s01_e01_skeleton3D.txt", frames(3, 0.1));
  write("a20_s02_e03_skeleton3D.txt", frames(4, 0.1));
  write("a13_s09_e02_skeleton3D.txt", zero + zero);
  const auto layout = fabl_core::load_joint_layout(std::string(FABL_CONFIG_SOURCE_DIR) + "/layouts/kinect_v1_20.yaml");
  std::vector<std::string> skipped;
  const auto ds = fabl_core::read_msr_dataset(dir_.string(), layout, "", &skipped);
  ASSERT_EQ(ds.sequences.size(), 2u);
  EXPECT_EQ(skipped, std::vector<std::string>{"a13_s09_e02"});
  EXPECT_EQ(ds.sequences[1].label, 19);
  EXPECT_EQ(ds.sequences[1].subject, 2);
  EXPECT_EQ(ds.class_names.size(), 20u);
  const auto list = write("list.txt", "a20_s02_e03\n");
  EXPECT_EQ(fabl_core::read_msr_dataset(dir_.string(), layout, list).sequences.size(), 1u);
  EXPECT_THROW(fabl_core::read_msr_dataset((dir_ / "nope").string(), layout), fabl_core::ParseError);
}

}  // namespace
