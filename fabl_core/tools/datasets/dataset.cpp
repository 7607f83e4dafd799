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

}  // namespace fabl_core
