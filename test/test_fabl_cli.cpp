// The installed `fabl` tool end to end: train, eval --json, predict, and its errors.
// The recordings are synthetic, written here in the Baxter format (15 OpenNI joints).

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

namespace
{

namespace fs = std::filesystem;

struct Result
{
  int exit_code{-1};
  std::string out, err;
};

std::string slurp(const fs::path & p)
{
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs fabl with @p args (already shell-quoted where needed), capturing stdout and stderr.
Result fabl(const std::string & args, const fs::path & scratch)
{
  const auto out = scratch / "stdout.txt", err = scratch / "stderr.txt";
  const std::string cmd = std::string(FABL_EXECUTABLE) + " " + args + " >" + out.string() + " 2>" + err.string();
  const int status = std::system(cmd.c_str());
  Result r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

/// A standing person (OpenNI order, z up) whose right hand (joint 6) rises in action 1, whose left hand
/// (joint 9) rises in action 2, and whose right hand moves forward in action 3.
std::string recording(int subject, int action, int repetition)
{
  std::mt19937 rng(static_cast<unsigned>(100 * subject + 10 * action + repetition));
  std::normal_distribution<double> noise(0.0, 0.005);
  const double base[15][3] = {
    {0, 0, 0.45}, {0, 0, 0.22}, {0, 0, 0}, {0, 0.15, 0.22}, {0, 0.18, -0.05}, {0, 0.2, -0.3},
    {0, -0.15, 0.22}, {0, -0.18, -0.05}, {0, -0.2, -0.3}, {0, 0.1, -0.45}, {0, 0.1, -0.9}, {0, 0.1, -1.3},
    {0, -0.1, -0.45}, {0, -0.1, -0.9}, {0, -0.1, -1.3}};
  const double size = 0.9 + 0.15 * subject;
  const int frames = 45 + 5 * repetition;
  std::ostringstream s;
  s.precision(4);
  for (int t = 0; t < frames; ++t) {
    const double lift = std::sin(M_PI * t / (frames - 1));
    for (int j = 0; j < 15; ++j) {
      double p[3] = {1.4 + base[j][0] * size, base[j][1] * size, base[j][2] * size};
      if (action == 1 && j == 5) {p[2] += 0.6 * lift * size;}
      if (action == 2 && j == 8) {p[2] += 0.6 * lift * size;}
      if (action == 3 && j == 5) {p[0] -= 0.4 * lift * size;}
      s << (t + 1) << ' ' << (j + 1) << ' ' << p[0] + noise(rng) << ' ' << p[1] + noise(rng) << ' ' << p[2] + noise(rng) << '\n';
    }
  }
  return s.str();
}

class FablCli : public ::testing::Test
{
protected:
  void SetUp() override
  {
    scratch_ = fs::path(::testing::TempDir()) / ("fabl_cli_" + std::to_string(::getpid()) + "_" +
      ::testing::UnitTest::GetInstance()->current_test_info()->name());
    data_ = scratch_ / "data";
    fs::create_directories(data_);
    for (int s = 1; s <= 2; ++s) {
      for (int a = 1; a <= 3; ++a) {
        for (int e = 1; e <= 5; ++e) {
          std::ofstream(data_ / ("s" + std::to_string(s) + "_a" + std::to_string(a) + "_e" + std::to_string(e) + ".txt"))
            << recording(s, a, e);
        }
      }
    }
  }
  void TearDown() override {fs::remove_all(scratch_);}

  Result run(const std::string & args) {return fabl(args, scratch_);}

  fs::path scratch_, data_;
};

TEST_F(FablCli, help_lists_the_subcommands)
{
  const auto r = run("--help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char * sub : {"train", "eval", "predict"}) {EXPECT_NE(r.out.find(sub), std::string::npos) << r.out;}
  EXPECT_EQ(run("eval --help").exit_code, 0);
}

TEST_F(FablCli, eval_json_reports_accuracies_confusion_and_folds)
{
  const auto r = run("-q eval --dataset baxter --data " + data_.string() + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["folds"].size(), 2u);
  EXPECT_EQ(j["classes"].size(), 8u);
  EXPECT_EQ(j["confusion"].size(), 8u);
  // Three clearly different motions, tested on the other person.
  EXPECT_GT(j["mean_class_accuracy"].get<double>(), 90.0);
  EXPECT_LE(j["overall_accuracy"].get<double>(), 100.0);
  int total = 0;
  for (const auto & row : j["confusion"]) {for (const auto & v : row) {total += v.get<int>();}}
  EXPECT_EQ(total, 30);
  EXPECT_EQ(j["folds"][0]["test_samples"].get<int>(), 15);
}

TEST_F(FablCli, eval_actions_keeps_the_classes_given_in_their_order)
{
  const auto all = nlohmann::json::parse(run("-q eval --data " + data_.string() + " --json").out);
  const auto names = all["classes"];
  const auto r = run("-q eval --data " + data_.string() + " --actions '3," + names[0].get<std::string>() + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["classes"].size(), 2u);
  EXPECT_EQ(j["classes"][0], names[2]);
  EXPECT_EQ(j["classes"][1], names[0]);
  int total = 0;
  for (const auto & row : j["confusion"]) {for (const auto & v : row) {total += v.get<int>();}}
  EXPECT_EQ(total, 20);  // 2 subjects x 2 actions x 5 repetitions
  const auto unknown = run("eval --data " + data_.string() + " --actions 2,waltz");
  EXPECT_NE(unknown.exit_code, 0);
  EXPECT_NE(unknown.err.find("--actions: 'waltz' is neither an action"), std::string::npos) << unknown.err;
  EXPECT_NE(unknown.err.find("1 " + names[0].get<std::string>()), std::string::npos) << unknown.err;
  const auto out_of_range = run("eval --data " + data_.string() + " --actions 0");
  EXPECT_NE(out_of_range.err.find("'0' is neither"), std::string::npos) << out_of_range.err;
  const auto twice = run("eval --data " + data_.string() + " --actions 2,2");
  EXPECT_NE(twice.err.find("action '2' is given twice"), std::string::npos) << twice.err;
  const auto none = run("eval --data " + data_.string() + " --actions 8");  // the idle class: no recordings here
  EXPECT_NE(none.exit_code, 0);
  EXPECT_NE(none.err.find("no recordings of these actions"), std::string::npos) << none.err;
}

TEST_F(FablCli, eval_paper_settings_and_ablations_run)
{
  const auto r = run("-q eval --data " + data_.string() + " --recipe paper --intercept paper --gamma-joint 0.1 "
      "--gamma-modality 1 --ablations --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char * v : {"fabl", "feature_only", "body_part_only"}) {
    EXPECT_TRUE(j["variants"].contains(v)) << v;
  }
  EXPECT_EQ(j["variants"]["feature_only"]["settings"]["gamma_joint"].get<double>(), 0.0);
  EXPECT_EQ(j["variants"]["body_part_only"]["settings"]["gamma_modality"].get<double>(), 0.0);
}

TEST_F(FablCli, train_then_predict_recognises_a_new_recording)
{
  const auto model = (scratch_ / "model.yaml").string();
  const auto t = run("-q train --data " + data_.string() + " --subjects 1 -o " + model);
  ASSERT_EQ(t.exit_code, 0) << t.err;
  ASSERT_TRUE(fs::exists(model));
  // With no flags the default recipe still chooses the second moments, the mirror augmentation and between
  // its features and the paper's histograms on the training data, and says so;
  // given, there is nothing to choose.
  EXPECT_NE(t.out.find("selected by cross-validation (4 candidates)"), std::string::npos) << t.out;
  EXPECT_TRUE(t.out.find("mirrored ") != std::string::npos || t.out.find("recipe paper,") != std::string::npos)
    << t.out;
  EXPECT_TRUE(t.out.find("second moments ") != std::string::npos || t.out.find("recipe paper,") != std::string::npos)
    << t.out;
  const auto given = run("-q train --data " + data_.string() + " --subjects 1 --second-moments true --mirror false -o " +
    model);
  ASSERT_EQ(given.exit_code, 0) << given.err;
  EXPECT_EQ(given.out.find("selected by cross-validation"), std::string::npos) << given.out;
  EXPECT_NE(slurp(model).find("second_moments: true"), std::string::npos);
  EXPECT_NE(slurp(model).find("angular_momentum: true"), std::string::npos);   // with them, unless refused
  EXPECT_NE(slurp(model).find("direction_histograms: true"), std::string::npos);   // likewise
  const auto products = run("-q train --data " + data_.string() + " --subjects 1 --second-moments true "
    "--angular-momentum false -o " + model);
  ASSERT_EQ(products.exit_code, 0) << products.err;
  EXPECT_NE(slurp(model).find("angular_momentum: false"), std::string::npos);
  EXPECT_NE(slurp(model).find("direction_histograms: true"), std::string::npos);   // each refused on its own
  const auto undirected = run("-q train --data " + data_.string() + " --subjects 1 --second-moments true "
    "--direction-histograms false -o " + model);
  ASSERT_EQ(undirected.exit_code, 0) << undirected.err;
  EXPECT_NE(slurp(model).find("direction_histograms: false"), std::string::npos);
  EXPECT_NE(slurp(model).find("angular_momentum: true"), std::string::npos);
  EXPECT_NE(slurp(model).find("couplings: true"), std::string::npos);   // the layout's mirrored pairs, by default
  const auto uncoupled = run("-q train --data " + data_.string() + " --subjects 1 --second-moments false "
    "--couplings false -o " + model);
  ASSERT_EQ(uncoupled.exit_code, 0) << uncoupled.err;
  EXPECT_NE(slurp(model).find("couplings: false"), std::string::npos);
  // The mirror augmentation when asked, and a value it does not know.
  const auto mirrored = run("-q train --data " + data_.string() + " --subjects 1 --second-moments false --mirror true -o " + model);
  ASSERT_EQ(mirrored.exit_code, 0) << mirrored.err;
  EXPECT_NE(mirrored.out.find("temporal crops of them, and the sequences mirrored"), std::string::npos) << mirrored.out;
  EXPECT_EQ(mirrored.out.find("selected by cross-validation"), std::string::npos) << mirrored.out;
  const auto bad = run("-q train --data " + data_.string() + " --mirror maybe -o " + model);
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("--mirror"), std::string::npos) << bad.err;
  for (const char * flag : {"--second-moments", "--extremes", "--angular-momentum", "--direction-histograms", "--couplings"}) {
    const auto not_a_bool = run("-q train --data " + data_.string() + " " + flag + " maybe -o " + model);
    EXPECT_NE(not_a_bool.exit_code, 0) << flag;
    EXPECT_NE(not_a_bool.err.find(std::string(flag) + ": maybe not in {true,false}"), std::string::npos) << not_a_bool.err;
  }
  const auto probe = scratch_ / "probe.txt";
  std::ofstream(probe) << recording(3, 2, 9);   // another person, action 2
  const auto p = run("predict --model " + model + " " + probe.string() + " --json");
  ASSERT_EQ(p.exit_code, 0) << p.err;
  const auto j = nlohmann::json::parse(p.out);
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0]["label"].get<std::string>(), "left arm up");
  EXPECT_EQ(j[0]["scores"].size(), 8u);
}

TEST_F(FablCli, feature_clip_is_the_default_recipe_s_and_can_be_set_off_or_refused)
{
  const auto model = (scratch_ / "clipped.yaml").string();
  const auto base = "-q train --data " + data_.string() + " --subjects 1 --second-moments false ";
  const auto standard = run(base + "-o " + model);
  ASSERT_EQ(standard.exit_code, 0) << standard.err;
  EXPECT_NE(slurp(model).find("clip: 1.5"), std::string::npos);   // the default recipe's
  const auto wider = run(base + "--feature-clip 2.5 -o " + model);
  ASSERT_EQ(wider.exit_code, 0) << wider.err;
  EXPECT_NE(slurp(model).find("clip: 2.5"), std::string::npos);
  const auto off = run(base + "--feature-clip 0 -o " + model);
  ASSERT_EQ(off.exit_code, 0) << off.err;
  EXPECT_EQ(slurp(model).find("clip:"), std::string::npos);   // 0: none, and no key
  const auto negative = run(base + "--feature-clip -1 -o " + model);
  EXPECT_NE(negative.exit_code, 0);
  EXPECT_NE(negative.err.find("--feature-clip"), std::string::npos) << negative.err;
  const auto paper = run("-q train --data " + data_.string() + " --recipe paper --feature-clip 1 -o " + model);
  EXPECT_NE(paper.exit_code, 0);
  EXPECT_NE(paper.err.find("--feature-clip: recipe 'paper'"), std::string::npos) << paper.err;
  const auto e = run("-q eval --data " + data_.string() + " --second-moments false --json");
  ASSERT_EQ(e.exit_code, 0) << e.err;
  EXPECT_EQ(nlohmann::json::parse(e.out)["settings"]["feature_clip"].get<double>(), 1.5);
}

TEST_F(FablCli, speed_exponent_is_the_default_recipe_s_and_can_be_set_off_or_refused)
{
  const auto model = (scratch_ / "speed.yaml").string();
  const auto base = "-q train --data " + data_.string() + " --subjects 1 --second-moments false ";
  const auto standard = run(base + "-o " + model);
  ASSERT_EQ(standard.exit_code, 0) << standard.err;
  EXPECT_NE(slurp(model).find("speed_exponent: 0.25"), std::string::npos);   // the default recipe's
  const auto off = run(base + "--speed-exponent 0 -o " + model);
  ASSERT_EQ(off.exit_code, 0) << off.err;
  EXPECT_NE(slurp(model).find("speed_exponent: 0\n"), std::string::npos);
  for (const char * bad : {"-0.5", "1.5", "fast"}) {
    const auto r = run(base + "--speed-exponent " + bad + " -o " + model);
    EXPECT_NE(r.exit_code, 0) << bad;
    EXPECT_NE(r.err.find("--speed-exponent"), std::string::npos) << bad << ": " << r.err;
  }
  const auto paper = run("-q train --data " + data_.string() + " --recipe paper --speed-exponent 0.5 -o " + model);
  EXPECT_NE(paper.exit_code, 0);
  EXPECT_NE(paper.err.find("--speed-exponent: recipe 'paper'"), std::string::npos) << paper.err;
  const auto e = run("-q eval --data " + data_.string() + " --second-moments false --json");
  ASSERT_EQ(e.exit_code, 0) << e.err;
  EXPECT_EQ(nlohmann::json::parse(e.out)["settings"]["speed_exponent"].get<double>(), 0.25);
}

TEST_F(FablCli, train_select_chooses_on_the_training_data_and_the_model_recognises)
{
  const auto model = (scratch_ / "selected.yaml").string();
  const auto t = run("train --data " + data_.string() + " --select -o " + model);
  ASSERT_EQ(t.exit_code, 0) << t.err;
  // 4 x 4 gammas at the depth of --levels, then with second moments, mirrored, the paper's histograms, then 3
  // body-part selections.
  EXPECT_NE(t.out.find("selected by cross-validation (22 candidates)"), std::string::npos) << t.out;
  // Only the right and left hands move in these recordings: the fewest joints tried (8) do as well as all
  // (ties go to fewer joints), and they include both hands.
  EXPECT_NE(t.out.find("joints 8 "), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("body-part selection: 8 of 15 joints"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("right_hand"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("left_hand"), std::string::npos) << t.out;
  const auto probe = scratch_ / "probe.txt";
  std::ofstream(probe) << recording(3, 3, 9);   // another person, action 3
  const auto p = run("predict --model " + model + " " + probe.string() + " --json");
  ASSERT_EQ(p.exit_code, 0) << p.err;
  EXPECT_EQ(nlohmann::json::parse(p.out)[0]["label"].get<std::string>(), "right pour");
}

TEST_F(FablCli, report_svgs_are_well_formed_with_a_row_and_column_per_class)
{
  const auto dir = scratch_ / "report";
  const auto r = run("-q eval --data " + data_.string() + " --report " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "summary.md"));
  EXPECT_NE(slurp(dir / "summary.md").find("![confusion matrix](confusion_loso.svg)"), std::string::npos);
  // Debian's python3 parses them as XML (a malformed file raises) and counts the class labels.
  const auto counts = scratch_ / "counts.txt";
  for (const char * svg : {"confusion_loso.svg", "joints_loso.svg", "modalities_loso.svg"}) {
    const std::string cmd = "/usr/bin/python3 -c \"import sys, xml.dom.minidom as m; d = m.parse(sys.argv[1]); "
      "t = d.getElementsByTagName('text'); print(d.documentElement.tagName, "
      "sum(e.getAttribute('class') == 'row-label' for e in t), sum(e.getAttribute('class') == 'col-label' for e in t))\" " +
      (dir / svg).string() + " > " + counts.string();
    ASSERT_EQ(std::system(cmd.c_str()), 0) << svg << " is not well-formed XML";
    const auto out = slurp(counts);
    if (std::string(svg) == "confusion_loso.svg") {
      EXPECT_EQ(out, "svg 8 8\n");   // the 8 Baxter actions, one row and one column each
    } else {
      EXPECT_EQ(out.rfind("svg ", 0), 0u) << out;
    }
  }
}

TEST_F(FablCli, missing_data_directory_fails_naming_it)
{
  const auto r = run("eval --data " + (scratch_ / "nowhere").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("nowhere"), std::string::npos) << r.err;
}

TEST_F(FablCli, malformed_recording_fails_naming_file_and_line)
{
  std::ofstream(data_ / "s1_a1_e1.txt") << "1 1 0.1 0.2 0.3\n1 2 0.1 oops 0.3\n";
  const auto r = run("eval --data " + data_.string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("s1_a1_e1.txt:2"), std::string::npos) << r.err;
}

TEST_F(FablCli, corrupt_model_fails_naming_the_file)
{
  const auto model = scratch_ / "bad.yaml";
  std::ofstream(model) << "format: fabl_model\nformat_version: 1\nlayout: [\n";
  const auto probe = scratch_ / "probe.txt";
  std::ofstream(probe) << recording(1, 1, 1);
  const auto r = run("predict --model " + model.string() + " " + probe.string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("bad.yaml"), std::string::npos) << r.err;
}

TEST_F(FablCli, bad_option_values_are_refused)
{
  EXPECT_NE(run("eval --data " + data_.string() + " --gamma-joint -1").exit_code, 0);
  EXPECT_NE(run("eval --data " + data_.string() + " --intercept sideways").exit_code, 0);
  EXPECT_NE(run("frobnicate").exit_code, 0);
  const auto csv = scratch_ / "ranges.csv";
  std::ofstream(csv) << "feature,joint,lo,hi\nHJPD_x,1,0,zero\n";
  const auto r = run("eval --data " + data_.string() + " --ranges " + csv.string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("ranges.csv:2"), std::string::npos) << r.err;
  // A model that could not be written is refused before the data are read, not after training.
  const auto missing = scratch_ / "no_such_folder" / "model.yaml";
  const auto no_folder = run("train --data " + data_.string() + " -o " + missing.string());
  EXPECT_NE(no_folder.exit_code, 0);
  EXPECT_NE(no_folder.err.find("no_such_folder' does not exist"), std::string::npos) << no_folder.err;
  EXPECT_EQ(no_folder.err.find("fabl: reading "), std::string::npos) << "the data were read first:\n" << no_folder.err;
  const auto folder = run("train --data " + data_.string() + " -o " + scratch_.string());
  EXPECT_NE(folder.exit_code, 0);
  EXPECT_NE(folder.err.find("is a folder, not a model file"), std::string::npos) << folder.err;
  // Likewise a report folder that cannot be made (a file is in its way): before the evaluation.
  const auto in_the_way = scratch_ / "a_file";
  std::ofstream(in_the_way) << "not a folder\n";
  const auto report = run("eval --data " + data_.string() + " --report " + (in_the_way / "report").string());
  EXPECT_NE(report.exit_code, 0);
  EXPECT_NE(report.err.find("cannot create report folder"), std::string::npos) << report.err;
  EXPECT_EQ(report.err.find("fabl: reading "), std::string::npos) << "the data were read first:\n" << report.err;
}

}  // namespace
