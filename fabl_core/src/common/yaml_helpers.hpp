#pragma once
// Internal: reading YAML with errors that name the source, the line and the key.
// yaml-cpp's own exceptions say neither the file nor the key, so every read goes through here.

#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "fabl_core/errors.hpp"

namespace fabl_core::detail
{

/// 1-based line of @p node, 0 when yaml-cpp does not know it.
inline std::size_t line_of(const YAML::Node & node)
{
  const auto mark = node.Mark();
  return mark.line >= 0 ? static_cast<std::size_t>(mark.line) + 1 : 0;
}

[[noreturn]] inline void fail(const std::string & source, const YAML::Node & node, const std::string & what)
{
  throw ParseError(source, line_of(node), what);
}

inline YAML::Node load_yaml_text(const std::string & text, const std::string & source)
{
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException & e) {
    throw ParseError(source, static_cast<std::size_t>(e.mark.line + 1), "malformed YAML: " + e.msg);
  }
}

/// Runs @p read, turning any yaml-cpp exception that the checks above did not foresee into a ParseError
/// naming @p source: a malformed file must end in a clear error, never in an exception nobody catches.
template<typename Read>
auto guarded(const std::string & source, Read read) -> decltype(read())
{
  try {
    return read();
  } catch (const YAML::Exception & e) {
    throw ParseError(source, e.mark.line >= 0 ? static_cast<std::size_t>(e.mark.line) + 1 : 0,
      std::string("unexpected YAML structure: ") + e.msg);
  }
}

/// The child @p key of map @p node; fails naming the key when it is missing.
inline YAML::Node require(const std::string & source, const YAML::Node & node, const std::string & key)
{
  if (!node.IsMap()) {fail(source, node, "expected a mapping with key '" + key + "'");}
  YAML::Node child = node[key];
  if (!child) {fail(source, node, "missing key '" + key + "'");}
  return child;
}

/// Converts a scalar to T; fails naming the key, the value and the expected type.
template<typename T>
T as(const std::string & source, const YAML::Node & node, const std::string & key, const char * expected)
{
  if (!node.IsScalar()) {fail(source, node, "key '" + key + "': expected " + expected);}
  try {
    return node.as<T>();
  } catch (const YAML::Exception &) {
    fail(source, node, "key '" + key + "': value '" + node.Scalar() + "' is not " + expected);
  }
}

template<typename T>
T get(const std::string & source, const YAML::Node & map, const std::string & key, const char * expected)
{
  return as<T>(source, require(source, map, key), key, expected);
}

/// Fails on any key of @p map not in @p allowed, so that typos do not pass silently.
inline void reject_unknown_keys(
  const std::string & source, const YAML::Node & map, const std::set<std::string> & allowed,
  const std::string & where)
{
  if (!map.IsMap()) {fail(source, map, where + ": expected a mapping of keys to values");}
  for (const auto & kv : map) {
    const auto key = kv.first.Scalar();
    if (allowed.count(key) == 0) {
      std::string list;
      for (const auto & a : allowed) {list += (list.empty() ? "" : ", ") + a;}
      fail(source, kv.first, "unknown key '" + key + "' in " + where + " (expected one of: " + list + ")");
    }
  }
}

/// A sequence of numbers; fails naming the key and the index of a bad element.
inline std::vector<double> as_doubles(const std::string & source, const YAML::Node & node, const std::string & key)
{
  if (!node.IsSequence()) {fail(source, node, "key '" + key + "': expected a list of numbers");}
  std::vector<double> out;
  out.reserve(node.size());
  for (std::size_t i = 0; i < node.size(); ++i) {
    out.push_back(as<double>(source, node[i], key + "[" + std::to_string(i) + "]", "a number"));
  }
  return out;
}

}  // namespace fabl_core::detail
