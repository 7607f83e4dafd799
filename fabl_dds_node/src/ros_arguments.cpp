#include "fabl_dds_node/ros_arguments.hpp"

#include "fabl_core/errors.hpp"

namespace fabl_dds_node
{

namespace
{

/// "from:=to" (with an optional "node:" prefix that limits the rule to that node).
bool split_rule(const std::string & rule, std::string & node, std::string & from, std::string & to)
{
  const auto assign = rule.find(":=");
  if (assign == std::string::npos || assign == 0 || assign + 2 >= rule.size()) {return false;}
  from = rule.substr(0, assign);
  to = rule.substr(assign + 2);
  node.clear();
  if (const auto colon = from.find(':'); colon != std::string::npos) {
    node = from.substr(0, colon);
    from = from.substr(colon + 1);
  }
  return !from.empty();
}

}  // namespace

std::string resolve_name(const std::string & name, const NodeName & node)
{
  if (name.empty()) {throw fabl_core::ConfigError("an empty topic name");}
  if (name[0] == '/') {return name;}
  if (name[0] == '~') {
    if (name.size() > 1 && name[1] != '/') {throw fabl_core::ConfigError("topic '" + name + "': ~ must be followed by /");}
    return node.fully_qualified() + name.substr(1);
  }
  return (node.ns == "/" ? "" : node.ns) + "/" + name;
}

std::string RosArguments::resolve_topic(const std::string & topic) const
{
  const std::string resolved = resolve_name(topic, node);
  for (const auto & [from, to] : remaps) {
    if (resolve_name(from, node) == resolved) {return resolve_name(to, node);}
  }
  return resolved;
}

std::vector<const char *> RosArguments::program_argv() const
{
  std::vector<const char *> v;
  for (const auto & a : program_args) {v.push_back(a.c_str());}
  return v;
}

RosArguments parse_ros_arguments(int argc, const char * const * argv, const NodeName & default_node)
{
  RosArguments a;
  a.node = default_node;
  if (argc > 0) {a.program_args.emplace_back(argv[0]);}
  bool ros = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--ros-args") {ros = true; continue;}
    if (!ros) {a.program_args.push_back(arg); continue;}
    if (arg == "--") {ros = false; continue;}
    const auto value = [&](const char * what) {
        if (i + 1 >= argc) {throw fabl_core::ConfigError("--ros-args " + arg + ": expected " + what + " after it");}
        return std::string(argv[++i]);
      };
    if (arg == "-r" || arg == "--remap") {
      const std::string rule = value("a rule from:=to");
      std::string node, from, to;
      if (!split_rule(rule, node, from, to)) {
        throw fabl_core::ConfigError("--ros-args " + arg + " '" + rule + "': expected [node:]from:=to");
      }
      if (!node.empty() && node != default_node.name) {continue;}   // a rule for another node
      if (from == "__node" || from == "__name") {
        a.node.name = to;
      } else if (from == "__ns") {
        a.node.ns = to;
      } else {
        a.remaps.emplace_back(from, to);
      }
    } else if (arg == "-p" || arg == "--param") {
      a.params.push_back(value("name:=value"));
    } else if (arg == "--params-file") {
      a.params_files.push_back(value("a parameter file"));
    } else if (arg == "-e" || arg == "--enclave") {
      a.enclave = value("an enclave");
    } else if (arg == "--log-level" || arg == "--log-file-name") {
      value("a value");   // accepted as ROS 2 does; this program logs to stderr only
    } else if (arg == "--enable-rosout-logs" || arg == "--disable-rosout-logs" || arg == "--enable-stdout-logs" ||
      arg == "--disable-stdout-logs" || arg == "--enable-external-lib-logs" || arg == "--disable-external-lib-logs")
    {
      continue;
    } else {
      throw fabl_core::ConfigError("--ros-args: unknown argument '" + arg + "' (known: -r/--remap, -p/--param, "
        "--params-file, -e/--enclave, --log-level)");
    }
  }
  a.node.validate();
  return a;
}

}  // namespace fabl_dds_node
