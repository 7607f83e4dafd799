// fabl_label: cuts a recording (a rosbag2 bag) into labelled examples by time ranges, written as the
// generic data set that `fabl train --dataset generic` reads.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include <CLI/CLI.hpp>

#include "fabl_core/errors.hpp"
#include "fabl_dds_node/bag_skeletons.hpp"
#include "fabl_core/skeleton/joint_layout.hpp"
#include "fabl_dds_node/conversions.hpp"
#include "fabl_dds_node/tracker_input.hpp"

namespace fs = std::filesystem;
using fabl_core::FablError;

namespace
{

struct Segment
{
  std::string label;
  double start{0.0}, end{0.0};
  int line{0};
};

std::string trim(std::string s)
{
  const auto a = s.find_first_not_of(" \t\r");
  const auto b = s.find_last_not_of(" \t\r");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

/// The header of an example's CSV: t, then <joint>_x,_y,_z by the layout's joint names (which the reader
/// checks), or positional x1,y1,z1... when the layout cannot be found here.
std::string csv_header(const std::string & layout_name, std::size_t joints)
{
  std::string h = "t";
  try {
    const auto layout = fabl_core::find_joint_layout(layout_name, fabl_dds_node::tracker_layout_dirs());
    if (layout.joints.size() == joints) {
      for (const auto & j : layout.joints) {h += "," + j.name + "_x," + j.name + "_y," + j.name + "_z";}
      return h;
    }
  } catch (const FablError &) {
  }
  for (std::size_t j = 1; j <= joints; ++j) {
    h += ",x" + std::to_string(j) + ",y" + std::to_string(j) + ",z" + std::to_string(j);
  }
  return h;
}

/// label,start,end per line (seconds from the recording's first skeleton message); '#' comments; an
/// optional header line.
std::vector<Segment> read_labels(const std::string & path)
{
  std::ifstream in(path);
  if (!in) {throw FablError(path + ": cannot be opened");}
  std::vector<Segment> out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const auto hash = line.find('#');
    if (hash != std::string::npos) {line.resize(hash);}
    if (trim(line).empty()) {continue;}
    std::vector<std::string> cols;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ','); ) {cols.push_back(trim(c));}
    const auto where = path + ":" + std::to_string(n) + ": ";
    if (cols.size() != 3) {throw FablError(where + "expected label,start,end (3 columns), found " + std::to_string(cols.size()));}
    if (out.empty() && cols[0] == "label" && cols[1] == "start") {continue;}   // the header
    Segment s;
    s.label = cols[0];
    s.line = n;
    try {
      std::size_t used = 0;
      s.start = std::stod(cols[1], &used);
      if (used != cols[1].size()) {throw std::invalid_argument("");}
      s.end = std::stod(cols[2], &used);
      if (used != cols[2].size()) {throw std::invalid_argument("");}
    } catch (const std::exception &) {
      throw FablError(where + "start and end must be numbers of seconds, found '" + cols[1] + "', '" + cols[2] + "'");
    }
    if (s.label.empty()) {throw FablError(where + "empty label");}
    if (!std::isfinite(s.start) || !std::isfinite(s.end) || s.start < 0.0 || s.end <= s.start) {
      throw FablError(where + "the range must be 0 <= start < end");
    }
    out.push_back(s);
  }
  if (out.empty()) {throw FablError(path + ": no labelled ranges");}
  return out;
}

struct Frame
{
  double time;    // s since the topic's first message (receive time)
  double stamp;   // the skeleton's own stamp
  std::vector<double> positions;
};

std::string file_name(const std::string & label)
{
  std::string s;
  for (char c : label) {s += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';}
  return s;
}

}  // namespace

int main(int argc, char ** argv)
{
  CLI::App app{"fabl_label - cut a recorded bag into labelled examples by time ranges and write them as the generic "
    "data set of `fabl train --dataset generic --data OUT/manifest.csv`.\n"
    "LABELS is a CSV of label,start,end: seconds from the first skeleton message of the bag (as `fabl_replay "
    "--bag` plays it); '#' starts a comment."};
  std::string bag_path, labels_path, out, topic_name, prefix;
  int subject = 1;
  long person = -1;
  bool append = false;
  app.add_option("--bag", bag_path, "The recording: a rosbag2 bag folder, or a .db3/.mcap file")->required();
  app.add_option("--labels", labels_path, "label,start,end per line")->required()->check(CLI::ExistingFile);
  app.add_option("--out", out, "The data set's folder (created): manifest.csv and one CSV per example")->required();
  app.add_option("--bag-topic", topic_name, "The skeleton topic (default: the bag's only one)");
  app.add_option("--person", person, "The person whose frames are cut (default: the one with the most frames)");
  app.add_option("--subject", subject, "Subject number of the examples in the manifest (the person performing)")
  ->capture_default_str();
  app.add_option("--prefix", prefix, "File name prefix of the examples (default: the bag's folder name)");
  app.add_flag("--append", append, "Add to an existing data set in --out (another recording, another subject)");
  CLI11_PARSE(app, argc, argv);
  try {
    const auto segments = read_labels(labels_path);
    fabl_dds_node::rosbag2::BagReader bag(bag_path);
    const auto topic = fabl_dds_node::choose_skeleton_topic(bag, topic_name, bag_path);
    std::map<std::uint32_t, std::vector<Frame>> persons;
    std::map<std::uint32_t, std::string> layouts;
    std::int64_t first = -1;
    std::size_t undecodable = 0, dropped = 0;
    fabl_dds_node::for_each_skeleton_frame(bag, topic, [&](std::int64_t t, const fabl_idl::msg::SkeletonArray & f) {
        if (first < 0) {first = t;}
        for (const auto & s : f.skeletons()) {
          persons[s.person_id()].push_back({(t - first) * 1e-9, fabl_dds_node::to_seconds(s.header().stamp()),
              std::vector<double>(s.positions().begin(), s.positions().end())});
          layouts[s.person_id()] = s.layout();
        }
      }, undecodable, dropped);
    if (persons.empty()) {throw FablError(bag_path + ": no skeletons on " + topic.name);}
    if (person < 0) {
      person = persons.begin()->first;
      for (const auto & [id, frames] : persons) {
        if (frames.size() > persons[static_cast<std::uint32_t>(person)].size()) {person = id;}
      }
    }
    const auto it = persons.find(static_cast<std::uint32_t>(person));
    if (it == persons.end()) {
      std::string ids;
      for (const auto & [id, f] : persons) {ids += (ids.empty() ? "" : ", ") + std::to_string(id);}
      throw FablError(bag_path + ": no person " + std::to_string(person) + " on " + topic.name + " (persons: " + ids + ")");
    }
    const auto & frames = it->second;
    const std::string layout = layouts[it->first].empty() ? "openni15" : layouts[it->first];
    std::fprintf(stderr, "[fabl_label] %s: person %ld, %zu frames over %.2f s on %s (layout %s)\n", bag_path.c_str(),
      person, frames.size(), frames.back().time, topic.name.c_str(), layout.c_str());
    if (undecodable + dropped > 0) {
      std::fprintf(stderr, "[fabl_label] warning: %zu messages did not decode, %zu tracker skeletons were incomplete\n",
        undecodable, dropped);
    }

    const fs::path dir(out);
    const auto manifest = dir / "manifest.csv";
    if (fs::exists(manifest) && !append) {
      throw FablError(manifest.string() + " exists (give --append to add to the data set)");
    }
    fs::create_directories(dir);
    const bool fresh = !fs::exists(manifest);
    std::ofstream list(manifest, std::ios::app);
    if (fresh) {list << "file,label,subject,layout\n";}
    if (prefix.empty()) {prefix = file_name(fs::absolute(bag_path).lexically_normal().filename().string());}
    std::map<std::string, int> count;
    for (const auto & seg : segments) {
      std::vector<const Frame *> cut;
      for (const auto & f : frames) {
        if (f.time >= seg.start && f.time <= seg.end) {cut.push_back(&f);}
      }
      if (cut.empty()) {
        throw FablError(labels_path + ":" + std::to_string(seg.line) + ": no frames of person " + std::to_string(person) +
                " between " + std::to_string(seg.start) + " and " + std::to_string(seg.end) + " s (the recording lasts " +
                std::to_string(frames.back().time) + " s)");
      }
      const auto file = prefix + "_" + file_name(seg.label) + "_" + std::to_string(++count[seg.label]) + "_l" +
        std::to_string(seg.line) + ".csv";
      std::ofstream csv(dir / file);
      csv << csv_header(layout, frames.front().positions.size() / 3) << '\n' << std::setprecision(9);
      for (const auto * f : cut) {
        csv << f->stamp - cut.front()->stamp;
        for (double v : f->positions) {csv << ',' << v;}
        csv << '\n';
      }
      if (!csv) {throw FablError((dir / file).string() + ": cannot be written");}
      list << file << ',' << seg.label << ',' << subject << ',' << layout << '\n';
      std::fprintf(stderr, "[fabl_label] %s %.2f-%.2f s: %zu frames -> %s%s\n", seg.label.c_str(), seg.start, seg.end,
        cut.size(), file.c_str(), cut.size() < 10 ? " (warning: very short)" : "");
    }
    if (!list) {throw FablError(manifest.string() + ": cannot be written");}
  } catch (const std::exception & e) {
    std::cerr << "fabl_label: error: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
