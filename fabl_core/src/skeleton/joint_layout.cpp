#include "fabl_core/skeleton/joint_layout.hpp"

#include <fstream>
#include <set>
#include <sstream>

#include "fabl_core/errors.hpp"
#include "fabl_core/skeleton/skeleton_sequence.hpp"
#include "skeleton/joint_layout_yaml.hpp"
#include "common/yaml_helpers.hpp"

namespace fabl_core
{

const char * to_string(BodySide side)
{
  switch (side) {
    case BodySide::left: return "left";
    case BodySide::right: return "right";
    case BodySide::center: break;
  }
  return "center";
}

int JointLayout::index_of(const std::string & joint_name) const
{
  for (int i = 0; i < size(); ++i) {
    if (joints[static_cast<std::size_t>(i)].name == joint_name) {return i;}
  }
  return -1;
}

void JointLayout::validate() const
{
  const std::string where = "layout '" + name + "': ";
  if (joints.empty()) {throw ConfigError(where + "has no joints");}
  std::set<std::string> names;
  for (const auto & j : joints) {
    if (j.name.empty()) {throw ConfigError(where + "a joint has an empty name");}
    if (!names.insert(j.name).second) {throw ConfigError(where + "joint '" + j.name + "' appears twice");}
  }
  if (torso < 0 || torso >= size()) {throw ConfigError(where + "torso index out of range");}
  int roots = 0;
  for (int i = 0; i < size(); ++i) {
    const auto & j = joints[static_cast<std::size_t>(i)];
    if (j.parent < -1 || j.parent >= size() || j.parent == i) {
      throw ConfigError(where + "joint '" + j.name + "' has an invalid parent");
    }
    if (j.parent == -1) {++roots;}
    // Walking up must reach the root within size() steps, otherwise the parents form a cycle.
    int p = j.parent;
    for (int steps = 0; p != -1; ++steps) {
      if (steps > size()) {throw ConfigError(where + "joint '" + j.name + "' is on a parent cycle");}
      p = joints[static_cast<std::size_t>(p)].parent;
    }
    if ((j.side == BodySide::center) != (j.mirror == -1)) {
      throw ConfigError(where + "joint '" + j.name + "': a sided joint needs a mirror and a central one none");
    }
    if (j.mirror != -1) {
      if (j.mirror < 0 || j.mirror >= size()) {throw ConfigError(where + "joint '" + j.name + "' has an invalid mirror");}
      const auto & m = joints[static_cast<std::size_t>(j.mirror)];
      if (m.mirror != i || m.side == j.side) {
        throw ConfigError(where + "joint '" + j.name + "' and its mirror '" + m.name + "' do not mirror each other");
      }
    }
  }
  if (roots != 1) {throw ConfigError(where + "expected exactly one root joint (without parent), found " + std::to_string(roots));}
}

JointLayout detail::joint_layout_from_yaml(const YAML::Node & root, const std::string & source)
{
  if (!root.IsMap()) {throw ParseError(source, 0, "a layout file must be a YAML mapping");}
  reject_unknown_keys(source, root, {"name", "torso", "joints", "description", "maps_to"}, "layout");

  JointLayout layout;
  layout.name = get<std::string>(source, root, "name", "a string");
  const YAML::Node joints = require(source, root, "joints");
  if (!joints.IsSequence() || joints.size() == 0) {fail(source, joints, "key 'joints': expected a non-empty list");}

  // First pass: names, so that parents and mirrors may refer to joints listed later.
  for (const auto & jn : joints) {
    if (!jn.IsMap()) {fail(source, jn, "each joint must be a mapping with at least 'name'");}
    reject_unknown_keys(source, jn, {"name", "parent", "side", "mirror"}, "joint");
    Joint j;
    j.name = get<std::string>(source, jn, "name", "a string");
    if (layout.index_of(j.name) != -1) {fail(source, jn, "joint '" + j.name + "' appears twice");}
    layout.joints.push_back(j);
  }
  auto resolve = [&](const YAML::Node & node, const std::string & key) {
      const auto ref = as<std::string>(source, node, key, "a joint name");
      const int idx = layout.index_of(ref);
      if (idx < 0) {fail(source, node, "key '" + key + "': no joint called '" + ref + "'");}
      return idx;
    };
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const YAML::Node jn = joints[i];
    Joint & j = layout.joints[i];
    if (jn["parent"] && !jn["parent"].IsNull()) {j.parent = resolve(jn["parent"], "parent");}
    if (jn["side"]) {
      const auto side = as<std::string>(source, jn["side"], "side", "left, right or center");
      if (side == "left") {j.side = BodySide::left;} else if (side == "right") {j.side = BodySide::right;} else if (side == "center") {
        j.side = BodySide::center;
      } else {fail(source, jn["side"], "key 'side': '" + side + "' is not left, right or center");}
    }
    if (jn["mirror"]) {j.mirror = resolve(jn["mirror"], "mirror");}
  }
  layout.torso = resolve(require(source, root, "torso"), "torso");
  if (const YAML::Node maps = root["maps_to"]) {
    if (!maps.IsMap()) {fail(source, maps, "key 'maps_to': expected target layouts, each mapping joint names to lists");}
    for (const auto & target : maps) {
      auto & m = layout.maps_to[target.first.Scalar()];
      if (!target.second.IsMap()) {fail(source, target.second, "key 'maps_to." + target.first.Scalar() + "': expected a mapping");}
      for (const auto & tj : target.second) {
        const std::string key = "maps_to." + target.first.Scalar() + "." + tj.first.Scalar();
        if (!tj.second.IsSequence() || tj.second.size() == 0) {fail(source, tj.second, "key '" + key + "': expected a list of joints");}
        for (const auto & src : tj.second) {m[tj.first.Scalar()].push_back(resolve(src, key));}
      }
    }
  }
  try {
    layout.validate();
  } catch (const ConfigError & e) {
    throw ParseError(source, line_of(root), e.what());
  }
  return layout;
}

JointLayout parse_joint_layout(const std::string & yaml_text, const std::string & source)
{
  return detail::guarded(source, [&] {return detail::joint_layout_from_yaml(detail::load_yaml_text(yaml_text, source), source);});
}

JointLayout load_joint_layout(const std::string & path)
{
  std::ifstream in(path);
  if (!in) {throw ParseError(path, 0, "cannot open layout file");}
  std::stringstream text;
  text << in.rdbuf();
  return parse_joint_layout(text.str(), path);
}

void detail::emit_joint_layout(YAML::Emitter & out, const JointLayout & layout)
{
  out << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << layout.name;
  out << YAML::Key << "torso" << YAML::Value << layout.joints.at(static_cast<std::size_t>(layout.torso)).name;
  out << YAML::Key << "joints" << YAML::Value << YAML::BeginSeq;
  for (const auto & j : layout.joints) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << j.name;
    if (j.parent >= 0) {out << YAML::Key << "parent" << YAML::Value << layout.joints[static_cast<std::size_t>(j.parent)].name;}
    if (j.side != BodySide::center) {
      out << YAML::Key << "side" << YAML::Value << to_string(j.side);
      out << YAML::Key << "mirror" << YAML::Value << layout.joints[static_cast<std::size_t>(j.mirror)].name;
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
}

std::string joint_layout_to_yaml(const JointLayout & layout)
{
  YAML::Emitter out;
  detail::emit_joint_layout(out, layout);
  return out.c_str();
}

std::vector<std::vector<int>> layout_mapping(const JointLayout & from, const JointLayout & to)
{
  std::vector<std::vector<int>> mapping(static_cast<std::size_t>(to.size()));
  if (from.name == to.name && from.size() == to.size()) {
    for (int j = 0; j < to.size(); ++j) {mapping[static_cast<std::size_t>(j)] = {j};}
    return mapping;
  }
  const auto it = from.maps_to.find(to.name);
  if (it == from.maps_to.end()) {
    throw InvalidInput("layout '" + from.name + "' has no mapping onto '" + to.name + "' (add maps_to." + to.name +
            " to its layout file)");
  }
  for (int tj = 0; tj < to.size(); ++tj) {
    const auto src = it->second.find(to.joints[static_cast<std::size_t>(tj)].name);
    if (src == it->second.end()) {
      throw InvalidInput("mapping '" + from.name + "' -> '" + to.name + "' leaves joint '" +
              to.joints[static_cast<std::size_t>(tj)].name + "' out");
    }
    mapping[static_cast<std::size_t>(tj)] = src->second;
  }
  return mapping;
}

void apply_layout_mapping(const std::vector<std::vector<int>> & mapping, const double * from, double * to)
{
  for (std::size_t tj = 0; tj < mapping.size(); ++tj) {
    double x = 0.0, y = 0.0, z = 0.0;
    for (int j : mapping[tj]) {
      x += from[3 * j];
      y += from[3 * j + 1];
      z += from[3 * j + 2];
    }
    const double n = static_cast<double>(mapping[tj].size());
    to[3 * tj] = x / n;
    to[3 * tj + 1] = y / n;
    to[3 * tj + 2] = z / n;
  }
}

SkeletonSequence map_to_layout(const SkeletonSequence & s, const JointLayout & from, const JointLayout & to)
{
  if (from.name == to.name && from.size() == to.size()) {return s;}
  const auto mapping = layout_mapping(from, to);
  if (s.joint_count != from.size()) {
    throw InvalidInput("sequence has " + std::to_string(s.joint_count) + " joints, layout '" + from.name + "' " +
            std::to_string(from.size()));
  }
  SkeletonSequence out;
  out.joint_count = to.size();
  out.timestamps = s.timestamps;
  out.positions.resize(s.frames(), 3 * to.size());
  std::vector<double> in(static_cast<std::size_t>(3 * from.size())), mapped(static_cast<std::size_t>(3 * to.size()));
  for (int f = 0; f < s.frames(); ++f) {
    for (int c = 0; c < 3 * from.size(); ++c) {in[static_cast<std::size_t>(c)] = s.positions(f, c);}
    apply_layout_mapping(mapping, in.data(), mapped.data());
    for (int c = 0; c < 3 * to.size(); ++c) {out.positions(f, c) = mapped[static_cast<std::size_t>(c)];}
  }
  return out;
}

JointLayout find_joint_layout(const std::string & name_or_path, const std::vector<std::string> & search_dirs)
{
  std::ifstream direct(name_or_path);
  if (direct) {return load_joint_layout(name_or_path);}
  std::string tried = name_or_path;
  for (const auto & dir : search_dirs) {
    const std::string candidate = dir + "/" + name_or_path + ".yaml";
    std::ifstream in(candidate);
    if (in) {return load_joint_layout(candidate);}
    tried += ", " + candidate;
  }
  throw ConfigError("layout '" + name_or_path + "' not found (tried: " + tried + ")");
}

}  // namespace fabl_core
