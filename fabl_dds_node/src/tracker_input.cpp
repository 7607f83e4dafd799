#include "fabl_dds_node/tracker_input.hpp"

#include <algorithm>
#include <charconv>
#include <cstdlib>

#include "fabl_core/errors.hpp"

namespace fabl_dds_node
{

InputKind parse_input_kind(const std::string & v)
{
  if (v == "skeletons") {return InputKind::skeletons;}
  if (v == "azure_kinect_markers") {return InputKind::azure_kinect_markers;}
  if (v == "openni_tf") {return InputKind::openni_tf;}
  throw fabl_core::ConfigError("input: '" + v + "' is not an input (skeletons, azure_kinect_markers or openni_tf)");
}

const char * to_string(InputKind k)
{
  switch (k) {
    case InputKind::azure_kinect_markers: return "azure_kinect_markers";
    case InputKind::openni_tf: return "openni_tf";
    case InputKind::skeletons: break;
  }
  return "skeletons";
}

std::string conventional_topic(InputKind k)
{
  switch (k) {
    case InputKind::azure_kinect_markers: return "/body_tracking_data";
    case InputKind::openni_tf: return "/tf";
    case InputKind::skeletons: break;
  }
  return "/fabl/skeletons";
}

std::string tracker_layout_name(InputKind k)
{
  switch (k) {
    case InputKind::azure_kinect_markers: return "azure_kinect_32";
    case InputKind::openni_tf: return "openni15";
    case InputKind::skeletons: break;
  }
  return "";
}

std::vector<std::string> tracker_layout_dirs()
{
  std::vector<std::string> dirs;
  if (const char * env = std::getenv("FABL_LAYOUT_PATH")) {
    std::string all = env;
    for (std::size_t at = 0; at <= all.size(); ) {
      const auto colon = std::min(all.find(':', at), all.size());
      if (colon > at) {dirs.push_back(all.substr(at, colon - at));}
      at = colon + 1;
    }
  }
  dirs.push_back(FABL_LAYOUTS_DIR);
  return dirs;
}

namespace
{

struct Body
{
  std_msgs::msg::Header header;
  std::array<bool, kAzureKinectJoints> have{};
  std::array<double, 3 * kAzureKinectJoints> xyz{};
  int count{0};
};

fabl_idl::msg::Skeleton & append(fabl_idl::msg::SkeletonArray & out, const std_msgs::msg::Header & header,
  std::uint32_t person, const char * layout, const double * xyz, int joints)
{
  out.skeletons().emplace_back();
  auto & s = out.skeletons().back();
  s.header(header);
  s.person_id(person);
  s.layout(layout);
  s.positions().assign(xyz, xyz + 3 * joints);
  return s;
}

}  // namespace

void markers_to_skeletons(const visualization_msgs::msg::MarkerArray & in, fabl_idl::msg::SkeletonArray & out,
  std::vector<InputDrop> & drops)
{
  out.skeletons().clear();
  std::map<std::uint32_t, Body> bodies;
  for (const auto & m : in.markers()) {
    if (m.action() != visualization_msgs::msg::Marker_Constants::ADD) {continue;}
    const std::int32_t id = m.id();
    const int joint = id % kAzureKinectIdsPerBody;
    if (id < 0 || joint >= kAzureKinectJoints) {
      drops.push_back({DropReason::bad_marker_id, "marker id " + std::to_string(id) +
          " (not body*100 + a joint 0.." + std::to_string(kAzureKinectJoints - 1) + ")"});
      continue;
    }
    auto & b = bodies[static_cast<std::uint32_t>(id / kAzureKinectIdsPerBody)];
    if (b.count == 0) {out.header(m.header());}
    if (!b.have[static_cast<std::size_t>(joint)]) {
      b.have[static_cast<std::size_t>(joint)] = true;
      ++b.count;
    }
    b.header = m.header();
    const auto & p = m.pose().position();
    b.xyz[static_cast<std::size_t>(3 * joint)] = p.x();
    b.xyz[static_cast<std::size_t>(3 * joint + 1)] = p.y();
    b.xyz[static_cast<std::size_t>(3 * joint + 2)] = p.z();
  }
  for (const auto & [body, b] : bodies) {
    if (b.count < kAzureKinectJoints) {
      drops.push_back({DropReason::incomplete_skeleton, "body " + std::to_string(body) + " with " +
          std::to_string(b.count) + " of " + std::to_string(kAzureKinectJoints) + " joint markers"});
      continue;
    }
    append(out, b.header, body, "azure_kinect_32", b.xyz.data(), kAzureKinectJoints);
  }
}

const std::array<const char *, 15> & openni_frame_names()
{
  static const std::array<const char *, 15> names = {
    "head", "neck", "torso", "left_shoulder", "left_elbow", "left_hand", "right_shoulder", "right_elbow",
    "right_hand", "left_hip", "left_knee", "left_foot", "right_hip", "right_knee", "right_foot"};
  return names;
}

namespace
{

// "kinect/left_shoulder_3" -> joint 3 of openni_frame_names(), user 3; false for any other frame.
bool parse_openni_frame(const std::string & child, int & joint, std::uint32_t & user)
{
  const auto slash = child.rfind('/');
  const std::string name = slash == std::string::npos ? child : child.substr(slash + 1);
  const auto underscore = name.rfind('_');
  if (underscore == std::string::npos || underscore + 1 == name.size()) {return false;}
  const char * first = name.data() + underscore + 1;
  const char * last = name.data() + name.size();
  const auto [end, ec] = std::from_chars(first, last, user);
  if (ec != std::errc() || end != last) {return false;}
  const auto base = name.substr(0, underscore);
  const auto & names = openni_frame_names();
  for (std::size_t j = 0; j < names.size(); ++j) {
    if (base == names[j]) {
      joint = static_cast<int>(j);
      return true;
    }
  }
  return false;
}

std::string missing_frames(const std::array<bool, 15> & have)
{
  std::string s;
  for (std::size_t j = 0; j < have.size(); ++j) {
    if (!have[j]) {s += (s.empty() ? "" : ", ") + std::string(openni_frame_names()[j]);}
  }
  return s;
}

bool same_stamp(const builtin_interfaces::msg::Time & a, const builtin_interfaces::msg::Time & b)
{
  return a.sec() == b.sec() && a.nanosec() == b.nanosec();
}

}  // namespace

void OpenniTfAssembler::add(const tf2_msgs::msg::TFMessage & in, fabl_idl::msg::SkeletonArray & out,
  std::vector<InputDrop> & drops)
{
  out.skeletons().clear();
  for (const auto & t : in.transforms()) {
    int joint = 0;
    std::uint32_t user = 0;
    if (!parse_openni_frame(t.child_frame_id(), joint, user)) {continue;}
    auto it = pending_.find(user);
    if (it == pending_.end()) {
      if (pending_.size() >= max_users_) {
        drops.push_back({DropReason::too_many_persons, "TF frames of user " + std::to_string(user)});
        continue;
      }
      it = pending_.emplace(user, Pending{}).first;
      it->second.stamp = t.header().stamp();
    }
    auto & p = it->second;
    if (!same_stamp(p.stamp, t.header().stamp())) {
      if (p.count > 0) {
        drops.push_back({DropReason::incomplete_skeleton, "user " + std::to_string(user) + ": TF frames missing: " +
            missing_frames(p.have)});
      }
      p = Pending{};
      p.stamp = t.header().stamp();
    }
    const auto j = static_cast<std::size_t>(joint);
    if (!p.have[j]) {
      p.have[j] = true;
      ++p.count;
    }
    p.frame_id = t.header().frame_id();
    p.xyz[3 * j] = t.transform().translation().x();
    p.xyz[3 * j + 1] = t.transform().translation().y();
    p.xyz[3 * j + 2] = t.transform().translation().z();
    if (p.count == static_cast<int>(p.have.size())) {
      std_msgs::msg::Header h;
      h.stamp(p.stamp);
      h.frame_id(p.frame_id);
      if (out.skeletons().empty()) {out.header(h);}
      append(out, h, user, "openni15", p.xyz.data(), 15);
      pending_.erase(it);
    }
  }
}

std::vector<int> azure_joint_sources(const fabl_core::JointLayout & azure, const fabl_core::JointLayout & recorded)
{
  const auto mapping = fabl_core::layout_mapping(azure, recorded);   // [recorded joint] -> azure joints
  std::vector<int> source(static_cast<std::size_t>(azure.size()), recorded.torso);
  for (std::size_t r = 0; r < mapping.size(); ++r) {
    for (int a : mapping[r]) {source[static_cast<std::size_t>(a)] = static_cast<int>(r);}
  }
  return source;
}

void append_as_markers(const fabl_idl::msg::Skeleton & s, const std::vector<int> & sources,
  visualization_msgs::msg::MarkerArray & out)
{
  for (std::size_t j = 0; j < sources.size(); ++j) {
    visualization_msgs::msg::Marker m;
    m.header(s.header());
    m.id(static_cast<std::int32_t>(s.person_id() * kAzureKinectIdsPerBody + j));
    m.type(visualization_msgs::msg::Marker_Constants::SPHERE);
    m.action(visualization_msgs::msg::Marker_Constants::ADD);
    m.lifetime().nanosec(250000000);
    m.scale().x(0.05);
    m.scale().y(0.05);
    m.scale().z(0.05);
    m.color().g(1.0f);
    m.color().a(1.0f);
    const auto at = static_cast<std::size_t>(3 * sources[j]);
    m.pose().position().x(s.positions()[at]);
    m.pose().position().y(s.positions()[at + 1]);
    m.pose().position().z(s.positions()[at + 2]);
    out.markers().push_back(std::move(m));
  }
}

void append_as_tf(const fabl_idl::msg::Skeleton & s, const std::string & camera_frame, tf2_msgs::msg::TFMessage & out)
{
  const auto & names = openni_frame_names();
  for (std::size_t j = 0; j < names.size(); ++j) {
    geometry_msgs::msg::TransformStamped t;
    t.header().stamp(s.header().stamp());
    t.header().frame_id(camera_frame);
    t.child_frame_id(std::string(names[j]) + "_" + std::to_string(s.person_id()));
    t.transform().translation().x(s.positions()[3 * j]);
    t.transform().translation().y(s.positions()[3 * j + 1]);
    t.transform().translation().z(s.positions()[3 * j + 2]);
    out.transforms().push_back(std::move(t));
  }
}

}  // namespace fabl_dds_node
