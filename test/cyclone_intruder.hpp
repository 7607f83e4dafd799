#pragma once
// A Cyclone DDS participant without credentials that forges behaviours and bridge commands (C types by
// idlc, in a translation unit of their own: their headers share names with Fast DDS's).

#include <string>

namespace fabl_workspace_test
{

class CycloneIntruder
{
public:
  /// @throws std::runtime_error when Cyclone refuses an entity.
  explicit CycloneIntruder(int domain);
  ~CycloneIntruder();
  CycloneIntruder(const CycloneIntruder &) = delete;
  CycloneIntruder & operator=(const CycloneIntruder &) = delete;

  void behavior(const std::string & label, double score);
  void command(const std::string & command);
  /// Readers matched by the behaviour and the command writers.
  unsigned matched_behaviors() const;
  unsigned matched_commands() const;

private:
  int participant_{0}, behaviors_{0}, commands_{0};
};

}  // namespace fabl_workspace_test
