#include "fabl_core/datasets/dataset.hpp"

#include <set>

namespace fabl_core
{

std::vector<int> Dataset::subjects() const
{
  std::set<int> s;
  for (const auto & seq : sequences) {s.insert(seq.subject);}
  return {s.begin(), s.end()};
}

void Dataset::note_mapping(const std::string & from, const std::string & to)
{
  for (auto & m : mappings) {
    if (m.from == from && m.to == to) {
      ++m.sequences;
      return;
    }
  }
  mappings.push_back({from, to, 1});
}

}  // namespace fabl_core
