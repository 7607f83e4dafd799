// fabl_render_markers: draws one MarkerArray of a bag's /fabl/markers topic (the node's RViz output) as SVG.

#include <fstream>
#include <iostream>

#include <CLI/CLI.hpp>

#include "fabl_dds_node/markers_svg.hpp"
#include "fabl_dds_node/message_types.hpp"
#include "fabl_dds_node/rosbag2/bag_reader.hpp"

int main(int argc, char ** argv)
{
  CLI::App app{"fabl_render_markers - draw the node's RViz markers (one message of a recorded bag) as an SVG picture"};
  std::string bag_path, topic{"/fabl/markers"}, out, view{"yz"}, label;
  long index = -1;
  app.add_option("--bag", bag_path, "A bag recorded with fabl_record (folder, or .db3/.mcap file)")->required();
  app.add_option("--topic", topic, "The markers' topic")->capture_default_str();
  app.add_option("--index", index, "Which message (0: the first; default: the last)");
  app.add_option("--label", label, "The first message whose label text starts with this (e.g. 'right pour')");
  app.add_option("--view", view, "Axes of the picture: yz (x is depth, as fabl synth and the Baxter data) or xy "
    "(z is depth, camera optical frames)")->check(CLI::IsMember({"yz", "xy"}))->capture_default_str();
  app.add_option("-o,--output", out, "SVG file to write")->required();
  CLI11_PARSE(app, argc, argv);
  try {
    fabl_dds_node::rosbag2::BagReader bag(bag_path);
    const auto * t = bag.topic(topic);
    if (!t) {throw std::runtime_error(bag_path + ": no topic " + topic);}
    if (t->type != "visualization_msgs/msg/MarkerArray") {throw std::runtime_error(topic + " is " + t->type + ", not a MarkerArray");}
    fabl_dds_node::Sample sample(fabl_dds_node::message_type(t->type));
    fabl_dds_node::rosbag2::BagMessage m;
    visualization_msgs::msg::MarkerArray chosen;
    long n = 0;
    bool found = false;
    while (bag.next(m)) {
      if (m.topic != topic || !sample.deserialize(m.data)) {continue;}
      const auto & a = *static_cast<visualization_msgs::msg::MarkerArray *>(sample.get());
      bool take = index < 0 || n == index;
      if (!label.empty()) {
        take = std::any_of(a.markers().begin(), a.markers().end(), [&](const auto & k) {return k.text().rfind(label, 0) == 0;});
      }
      if (take) {
        chosen = a;
        found = true;
        if (index >= 0 || !label.empty()) {break;}
      }
      ++n;
    }
    if (!found) {throw std::runtime_error(bag_path + ": no such message on " + topic + " (" + std::to_string(n) + " there)");}
    std::ofstream(out) << fabl_dds_node::markers_svg(chosen, view);
    std::cerr << "[fabl_render_markers] " << chosen.markers().size() << " markers -> " << out << std::endl;
  } catch (const std::exception & e) {
    std::cerr << "fabl_render_markers: error: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
