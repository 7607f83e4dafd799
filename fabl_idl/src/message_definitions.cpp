#include "fabl_idl/message_definitions.hpp"

#include <set>
#include <sstream>
#include <vector>

namespace fabl_idl
{

namespace
{

const char * text_of(const std::string & type)
{
  for (std::size_t i = 0; i < detail::kMessageTextCount; ++i) {
    if (type == detail::kMessageTexts[i].type) {return detail::kMessageTexts[i].text;}
  }
  return nullptr;
}

bool is_primitive(const std::string & t)
{
  static const std::set<std::string> primitives{"bool", "byte", "char", "float32", "float64", "int8", "uint8",
    "int16", "uint16", "int32", "uint32", "int64", "uint64", "string", "wstring"};
  return primitives.count(t) > 0;
}

/// The message types that the fields of @p text use, in the order of their first field, as package/msg/Type.
std::vector<std::string> used_types(const std::string & package, const std::string & text)
{
  std::vector<std::string> out;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line); ) {
    line = line.substr(0, line.find('#'));
    std::istringstream words(line);
    std::string t;
    if (!(words >> t)) {continue;}
    t = t.substr(0, t.find('['));     // arrays: T[], T[3], T[<=3]
    t = t.substr(0, t.find("<="));    // bounded strings: string<=10
    if (is_primitive(t)) {continue;}
    const auto slash = t.find('/');
    const std::string full = slash == std::string::npos ? package + "/msg/" + t :
      t.substr(0, slash) + "/msg/" + t.substr(slash + 1);
    out.push_back(full);
  }
  return out;
}

std::string with_newline(std::string s)
{
  if (!s.empty() && s.back() != '\n') {s += '\n';}
  return s;
}

}  // namespace

std::string ros2msg_definition(const std::string & type)
{
  const char * own = text_of(type);
  if (own == nullptr) {return {};}
  std::string out = with_newline(own);
  // Depth first, each type once, in the order the fields name them.
  std::set<std::string> seen{type};
  std::vector<std::string> pending;
  const auto push_used = [&](const std::string & t, const char * text) {
      const auto used = used_types(t.substr(0, t.find('/')), text);
      for (auto it = used.rbegin(); it != used.rend(); ++it) {pending.push_back(*it);}
    };
  push_used(type, own);
  while (!pending.empty()) {
    const std::string t = pending.back();
    pending.pop_back();
    if (!seen.insert(t).second) {continue;}
    const char * text = text_of(t);
    if (text == nullptr) {continue;}   // every used type is defined here; a test checks it
    const auto slash = t.find("/msg/");
    out += std::string(80, '=') + "\nMSG: " + t.substr(0, slash) + "/" + t.substr(slash + 5) + "\n" + with_newline(text);
    push_used(t, text);
  }
  return out;
}

}  // namespace fabl_idl
