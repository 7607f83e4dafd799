// CAD-60 and the generic format on fixtures written here, malformed files included; layout mappings.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "fabl_core/datasets/cad60_reader.hpp"
#include "fabl_core/errors.hpp"
#include "fabl_core/datasets/generic_reader.hpp"
#include "fabl_core/skeleton/joint_layout.hpp"

namespace
{

namespace fs = std::filesystem;
const std::string kLayouts = std::string(FABL_CONFIG_SOURCE_DIR) + "/layouts/";

/// The generic-format tests' layout: a torso and two joints.
fabl_core::JointLayout three_joints()
{
  return fabl_core::parse_joint_layout(
    "name: three\ntorso: t\njoints:\n  - {name: t}\n  - {name: a, parent: t}\n  - {name: b, parent: t}\n", "three");
}

/// One CAD-60 line: frame, 11 x (9 orientation, conf, x y z mm, conf), 4 x (x y z mm, conf), trailing comma.
std::string cad60_line(int frame, double offset_mm)
{
  std::string s = std::to_string(frame) + ",";
  for (int j = 0; j < 11; ++j) {
    for (int k = 0; k < 9; ++k) {s += (k % 4 == 0 ? "1," : "0,");}
    s += "1," + std::to_string(100.0 * j + offset_mm) + ",200," + std::to_string(2000 + j) + ",1,";
  }
  for (int j = 11; j < 15; ++j) {s += std::to_string(100.0 * j + offset_mm) + ",200," + std::to_string(2000 + j) + ",1,";}
  return s + "\n";
}

class DatasetReaders : public ::testing::Test
{
protected:
  void SetUp() override
  {
    dir_ = fs::path(::testing::TempDir()) / ("readers_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override {fs::remove_all(dir_);}
  std::string write(const fs::path & rel, const std::string & text)
  {
    fs::create_directories((dir_ / rel).parent_path());
    std::ofstream(dir_ / rel) << text;
    return (dir_ / rel).string();
  }
  template<typename F>
  void expect_parse_error(F f, const std::string & file_fragment, std::size_t line)
  {
    try {
      f();
      FAIL() << "expected ParseError";
    } catch (const fabl_core::ParseError & e) {
      EXPECT_NE(std::string(e.what()).find(file_fragment), std::string::npos) << e.what();
      EXPECT_EQ(e.line(), line) << e.what();
    }
  }
  fs::path dir_;
};

TEST_F(DatasetReaders, cad60_sequence_positions_in_metres)
{
  const auto p = write("data1/0512.txt", cad60_line(1, 0) + cad60_line(2, 10) + "END\n");
  const auto s = fabl_core::read_cad60_sequence(p);
  ASSERT_EQ(s.frames(), 2);
  ASSERT_EQ(s.joint_count, 15);
  // Joint 4 (right shoulder) of frame 2: x = (100 * 5 + 10) mm, z = 2005 mm.
  EXPECT_NEAR(s.position(1, 5).x(), 0.510, 1e-12);
  EXPECT_NEAR(s.position(1, 5).z(), 2.005, 1e-12);
  // Joint 12 (right hand, a 4-value joint).
  EXPECT_NEAR(s.position(0, 12).x(), 1.2, 1e-12);
}

TEST_F(DatasetReaders, cad60_malformed_files_name_file_and_line)
{
  auto bad = cad60_line(1, 0);
  bad.replace(bad.find(",200,"), 5, ",x00,");
  expect_parse_error([&] {fabl_core::read_cad60_sequence(write("a.txt", bad + "END\n"));}, "a.txt", 1);
  expect_parse_error([&] {fabl_core::read_cad60_sequence(write("b.txt", cad60_line(1, 0) + "1,2,3,\nEND\n"));}, "b.txt", 2);
  expect_parse_error([&] {fabl_core::read_cad60_sequence(write("c.txt", cad60_line(1, 0)));}, "c.txt", 1);   // no END
  expect_parse_error([&] {fabl_core::read_cad60_sequence(write("d.txt", "END\n"));}, "d.txt", 0);
}

TEST_F(DatasetReaders, cad60_dataset_reports_missing_and_unlabelled_sequences)
{
  write("data1/activityLabel.txt", "0512,drinking water,\n0513,still,,\n\n0999,talking on the phone,\n");
  write("data1/0512.txt", cad60_line(1, 0) + "END\n");
  write("data1/0513.txt", cad60_line(1, 5) + "END\n");
  write("data1/0777.txt", cad60_line(1, 5) + "END\n");   // no label
  write("data2/activityLabel.txt", "1001,drinking water,\n");
  write("data2/1001.txt", cad60_line(1, 0) + cad60_line(2, 1) + "END\n");
  const auto layout = fabl_core::load_joint_layout(kLayouts + "cad60_15.yaml");
  std::vector<std::string> skipped;
  const auto ds = fabl_core::read_cad60_dataset(dir_.string(), layout, {}, &skipped);
  EXPECT_EQ(ds.sequences.size(), 3u);
  EXPECT_EQ(ds.class_names, (std::vector<std::string>{"drinking water", "still"}));
  EXPECT_EQ(ds.subjects(), (std::vector<int>{1, 2}));
  ASSERT_EQ(skipped.size(), 2u);
  EXPECT_NE(skipped[0].find("0999.txt: listed but missing"), std::string::npos);
  EXPECT_NE(skipped[1].find("0777.txt: no label"), std::string::npos);
  EXPECT_EQ(fabl_core::read_cad60_dataset(dir_.string(), layout, {"still"}).sequences.size(), 2u);
  write("data3/activityLabel.txt", "onlyid\n");
  expect_parse_error([&] {fabl_core::read_cad60_dataset(dir_.string(), layout);}, "activityLabel.txt", 1);
}

TEST_F(DatasetReaders, generic_manifest_and_sequences)
{
  const auto three = three_joints();
  write("seq1.csv", "t,x1,y1,z1,x2,y2,z2,x3,y3,z3\n0,0,0,0,1,0,0,0,1,0\n0.033,0,0,0,1,0.1,0,0,1,0\n");
  write("seq2.csv", "0,0,0,0,1,0,0,0,1,0\n");
  const auto m = write("manifest.csv", "# my recordings\nfile,label,subject\nseq1.csv,wave,1\nseq2.csv,bow,2\n");
  const auto ds = fabl_core::read_generic_dataset(m, three, [](const std::string &) -> fabl_core::JointLayout {
        throw fabl_core::ConfigError("no layouts here");});
  ASSERT_EQ(ds.sequences.size(), 2u);
  EXPECT_EQ(ds.class_names, (std::vector<std::string>{"wave", "bow"}));
  EXPECT_EQ(ds.sequences[0].skeleton.frames(), 2);
  EXPECT_DOUBLE_EQ(ds.sequences[0].skeleton.timestamps[1], 0.033);
  EXPECT_DOUBLE_EQ(ds.sequences[0].skeleton.position(1, 1).y(), 0.1);
  EXPECT_EQ(ds.sequences[1].subject, 2);
}

TEST_F(DatasetReaders, generic_manifest_start_end_columns_cut_segments_of_a_long_recording)
{
  const auto three = three_joints();
  auto none = [](const std::string &) -> fabl_core::JointLayout {throw fabl_core::ConfigError("none");};
  std::string session;
  for (int t = 0; t < 10; ++t) {session += std::to_string(t * 0.5) + ",0,0,0," + std::to_string(t) + ",0,0,0,1,0\n";}
  write("session.csv", session);
  // The columns in another order, start,end on two rows, the whole file on the third (cells left empty).
  const auto m = write("segments.csv", "label,file,start,end,subject\nwave,session.csv,1.0,2.0,3\nbow,session.csv,3.5,4.5,3\n"
    "all,session.csv,,,4\n");
  const auto ds = fabl_core::read_generic_dataset(m, three, none);
  ASSERT_EQ(ds.sequences.size(), 3u);
  EXPECT_EQ(ds.sequences[0].skeleton.frames(), 3);   // t = 1.0, 1.5, 2.0
  EXPECT_DOUBLE_EQ(ds.sequences[0].skeleton.timestamps[0], 1.0);
  EXPECT_DOUBLE_EQ(ds.sequences[0].skeleton.position(0, 1).x(), 2.0);
  EXPECT_EQ(ds.sequences[1].skeleton.frames(), 3);
  EXPECT_EQ(ds.sequences[0].id, "session.csv@1.0-2.0");
  EXPECT_EQ(ds.sequences[2].skeleton.frames(), 10);
  EXPECT_EQ(ds.sequences[2].subject, 4);
  const auto outside = write("outside.csv", "file,label,subject,start,end\nsession.csv,wave,1,20,30\n");
  expect_parse_error([&] {fabl_core::read_generic_dataset(outside, three, none);}, "outside.csv", 2);
  const auto reversed = write("reversed.csv", "file,label,subject,start,end\nsession.csv,wave,1,3,2\n");
  expect_parse_error([&] {fabl_core::read_generic_dataset(reversed, three, none);}, "reversed.csv", 2);
  const auto half = write("half.csv", "file,label,subject,start\nsession.csv,wave,1,3\n");
  expect_parse_error([&] {fabl_core::read_generic_dataset(half, three, none);}, "half.csv", 1);
}

TEST_F(DatasetReaders, generic_malformed_files_name_file_and_line)
{
  const auto three = three_joints();
  auto none = [](const std::string &) -> fabl_core::JointLayout {throw fabl_core::ConfigError("none");};
  write("short.csv", "0,0,0,0,1,0,0,0,1,0\n0.1,0,0,0,1,0,0,0,1\n");
  write("nan.csv", "0,0,0,0,1,0,0,0,1,0\n0.1,0,0,nan,1,0,0,0,1,0\n");
  write("back.csv", "1,0,0,0,1,0,0,0,1,0\n0.5,0,0,0,1,0,0,0,1,0\n");
  expect_parse_error([&] {fabl_core::read_generic_sequence((dir_ / "short.csv").string(), three);}, "short.csv", 2);
  expect_parse_error([&] {fabl_core::read_generic_sequence((dir_ / "nan.csv").string(), three);}, "nan.csv", 2);
  expect_parse_error([&] {fabl_core::read_generic_sequence((dir_ / "back.csv").string(), three);}, "back.csv", 2);
  const auto bad_header = write("m1.csv", "path,label,subject\n");
  expect_parse_error([&] {fabl_core::read_generic_dataset(bad_header, three, none);}, "m1.csv", 1);
  const auto bad_subject = write("m2.csv", "file,label,subject\nshort.csv,wave,one\n");
  expect_parse_error([&] {fabl_core::read_generic_dataset(bad_subject, three, none);}, "m2.csv", 2);
  const auto missing = write("m3.csv", "file,label,subject\nabsent.csv,wave,1\n");
  expect_parse_error([&] {fabl_core::read_generic_dataset(missing, three, none);}, "absent.csv", 0);
  const auto unknown_layout = write("m4.csv", "file,label,subject,layout\nshort.csv,wave,1,kinect_v9\n");
  expect_parse_error([&] {fabl_core::read_generic_dataset(unknown_layout, three, none);}, "m4.csv", 2);
}

TEST_F(DatasetReaders, a_generic_header_is_checked_against_the_layouts_joint_names)
{
  const auto three = fabl_core::parse_joint_layout(
    "name: three\ntorso: Torso\njoints:\n  - {name: Torso}\n  - {name: hand, parent: Torso}\n"
    "  - {name: foot, parent: Torso}\n", "three");
  const std::string frame = "0,0,0,0,1,0,0,0,1,0\n";
  // Joint names (any case, _ or .), positional names, and no header at all are all read.
  for (const char * header : {"t,torso_x,torso_y,torso_z,hand_x,hand_y,hand_z,foot_x,foot_y,foot_z\n",
      "time,Torso.X,Torso.Y,Torso.Z,HAND.x,hand.y,hand.z,foot_x,foot_y,foot_z\n", "t,x1,y1,z1,x2,y2,z2,x3,y3,z3\n", ""})
  {
    write("ok.csv", header + frame);
    EXPECT_EQ(fabl_core::read_generic_sequence((dir_ / "ok.csv").string(), three).frames(), 1) << header;
  }
  // Joints in another order: the error names the column, what it expected and the layout.
  write("swapped.csv", "t,torso_x,torso_y,torso_z,foot_x,foot_y,foot_z,hand_x,hand_y,hand_z\n" + frame);
  try {
    fabl_core::read_generic_sequence((dir_ / "swapped.csv").string(), three);
    FAIL() << "a header in another joint order was read";
  } catch (const fabl_core::ParseError & e) {
    EXPECT_EQ(e.line(), 1u);
    EXPECT_NE(std::string(e.what()).find("column 5 'foot_x': expected 'hand_x' (joint 2 of layout three"),
      std::string::npos) << e.what();
  }
  write("four.csv", "t,torso_x,torso_y,torso_z,hand_x,hand_y,hand_z\n0,0,0,0,1,0,0\n");
  expect_parse_error([&] {fabl_core::read_generic_sequence((dir_ / "four.csv").string(), three);}, "four.csv", 1);
  write("notime.csv", "frame,x1,y1,z1,x2,y2,z2,x3,y3,z3\n" + frame);
  expect_parse_error([&] {fabl_core::read_generic_sequence((dir_ / "notime.csv").string(), three);}, "notime.csv", 1);
}

TEST_F(DatasetReaders, generic_nan_frames_are_refused_or_dropped_and_counted)
{
  const auto three = three_joints();
  write("lost.csv", "0,0,0,0,1,0,0,0,1,0\n0.1,nan,nan,nan,1,0,0,0,1,0\n0.2,0,0,0,1,inf,0,0,1,0\n0.3,0,0,0,2,0,0,0,1,0\n");
  const auto file = (dir_ / "lost.csv").string();
  expect_parse_error([&] {fabl_core::read_generic_sequence(file, three);}, "lost.csv", 2);
  fabl_core::GenericReadOptions drop;
  drop.drop_nan_frames = true;
  std::size_t dropped = 0;
  const auto s = fabl_core::read_generic_sequence(file, three, drop, &dropped);
  EXPECT_EQ(dropped, 2u);
  ASSERT_EQ(s.frames(), 2);
  EXPECT_DOUBLE_EQ(s.timestamps[1], 0.3);
  EXPECT_DOUBLE_EQ(s.position(1, 1).x(), 2.0);
  // A NaN time is an error either way; a file of NaN frames only has no frames.
  write("nan_time.csv", "0,0,0,0,1,0,0,0,1,0\nnan,0,0,0,1,0,0,0,1,0\n");
  expect_parse_error([&] {fabl_core::read_generic_sequence((dir_ / "nan_time.csv").string(), three, drop);}, "nan_time.csv", 2);
  write("all_nan.csv", "0,nan,0,0,1,0,0,0,1,0\n");
  expect_parse_error([&] {fabl_core::read_generic_sequence((dir_ / "all_nan.csv").string(), three, drop);}, "all_nan.csv", 0);
  // Through the manifest, the drop is reported per file.
  const auto m = write("m.csv", "file,label,subject\nlost.csv,wave,1\n");
  std::vector<std::string> notes;
  const auto ds = fabl_core::read_generic_dataset(m, three, nullptr, drop, &notes);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("lost.csv: dropped 2 frames with NaN"), std::string::npos) << notes[0];
  EXPECT_TRUE(ds.mappings.empty());
}

TEST_F(DatasetReaders, the_generic_manifest_names_its_layout_and_mappings_are_recorded)
{
  const auto three = three_joints();
  const auto two = fabl_core::parse_joint_layout(
    "name: two\ntorso: t\njoints:\n  - {name: t}\n  - {name: a, parent: t}\nmaps_to:\n  three: {t: [t], a: [a], b: [a]}\n",
    "two");
  write("s3.csv", "0,0,0,0,1,0,0,0,1,0\n");
  write("s2.csv", "0,0,0,0,1,0,0\n");
  const auto m = write("m.csv", "file,label,subject,layout\ns3.csv,wave,1,\ns3.csv,wave,2,three\ns2.csv,bow,1,two\n"
    "s2.csv,bow,2,two\n");
  EXPECT_EQ(fabl_core::generic_manifest_layout(m), "three");
  EXPECT_EQ(fabl_core::generic_manifest_layout(write("n.csv", "file,label,subject\ns3.csv,wave,1\n")), "");
  const auto ds = fabl_core::read_generic_dataset(m, three, [&](const std::string & name) {
        if (name == "two") {return two;}
        throw fabl_core::ConfigError("unknown " + name);
      });
  ASSERT_EQ(ds.mappings.size(), 1u);
  EXPECT_EQ(ds.mappings[0].from, "two");
  EXPECT_EQ(ds.mappings[0].to, "three");
  EXPECT_EQ(ds.mappings[0].sequences, 2);
}

TEST(LayoutMapping, every_shipped_layout_maps_onto_the_15_openni_parts)
{
  const auto openni = fabl_core::load_joint_layout(kLayouts + "openni15.yaml");
  for (const char * name : {"kinect_v1_20", "kinect_v2_25", "azure_kinect_32", "cad60_15"}) {
    const auto from = fabl_core::load_joint_layout(kLayouts + name + ".yaml");
    fabl_core::SkeletonSequence s;
    s.joint_count = from.size();
    s.positions = fabl_core::FrameMatrix::Random(4, 3 * from.size());
    s.timestamps = {0, 1, 2, 3};
    const auto m = fabl_core::map_to_layout(s, from, openni);
    EXPECT_EQ(m.joint_count, 15) << name;
    // The subject's right hand stays the subject's right hand.
    const int rh = from.maps_to.at("openni15").at("right_hand").front();
    EXPECT_EQ(from.joints[static_cast<std::size_t>(rh)].side, fabl_core::BodySide::right) << name;
    EXPECT_EQ(m.position(2, openni.index_of("right_hand")), s.position(2, rh)) << name;
  }
  // Azure's torso is the mean of navel and chest.
  const auto azure = fabl_core::load_joint_layout(kLayouts + "azure_kinect_32.yaml");
  fabl_core::SkeletonSequence s;
  s.joint_count = 32;
  s.positions = fabl_core::FrameMatrix::Zero(1, 96);
  s.positions(0, 3 * azure.index_of("spine_navel")) = 1.0;
  s.positions(0, 3 * azure.index_of("spine_chest")) = 2.0;
  s.timestamps = {0};
  EXPECT_DOUBLE_EQ(fabl_core::map_to_layout(s, azure, openni).position(0, openni.torso).x(), 1.5);
}

TEST(LayoutMapping, missing_mapping_is_an_error)
{
  const auto openni = fabl_core::load_joint_layout(kLayouts + "openni15.yaml");
  const auto kinect = fabl_core::load_joint_layout(kLayouts + "kinect_v1_20.yaml");
  fabl_core::SkeletonSequence s;
  s.joint_count = 15;
  s.positions = fabl_core::FrameMatrix::Zero(1, 45);
  s.timestamps = {0};
  EXPECT_THROW(fabl_core::map_to_layout(s, openni, kinect), fabl_core::InvalidInput);
  EXPECT_EQ(fabl_core::map_to_layout(s, openni, openni).joint_count, 15);
}

}  // namespace
