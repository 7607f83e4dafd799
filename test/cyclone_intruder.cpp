#include "cyclone_intruder.hpp"

#include <stdexcept>
#include <vector>

#include <dds/dds.h>

#include "fabl_idl/msg/Behavior.h"        // Cyclone's C types (idlc)
#include "fabl_idl/msg/BridgeCommand.h"

namespace fabl_workspace_test
{

namespace
{

dds_topic_descriptor_t ros2_named(const dds_topic_descriptor_t & d, const char * name)
{
  dds_topic_descriptor_t copy = d;
  copy.m_typename = name;   // ROS 2's type name, as Fast DDS's types carry it
  return copy;
}

int check(int entity, const char * what)
{
  if (entity < 0) {throw std::runtime_error(std::string("Cyclone DDS: ") + what + ": " + dds_strretcode(entity));}
  return entity;
}

}  // namespace

CycloneIntruder::CycloneIntruder(int domain)
{
  static const auto behavior = ros2_named(fabl_idl_msg_Behavior_desc, "fabl_idl::msg::dds_::Behavior_");
  static const auto command = ros2_named(fabl_idl_msg_BridgeCommand_desc, "fabl_idl::msg::dds_::BridgeCommand_");
  participant_ = check(dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr), "participant");
  dds_qos_t * qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  behaviors_ = check(dds_create_writer(participant_, check(dds_create_topic(participant_, &behavior, "rt/fabl/behaviors",
    nullptr, nullptr), "topic"), qos, nullptr), "writer");
  commands_ = check(dds_create_writer(participant_, check(dds_create_topic(participant_, &command, "rt/fabl/bridge/command",
    nullptr, nullptr), "topic"), qos, nullptr), "writer");
  dds_delete_qos(qos);
}

CycloneIntruder::~CycloneIntruder() {dds_delete(participant_);}

void CycloneIntruder::behavior(const std::string & label, double score)
{
  std::vector<char> l(label.begin(), label.end());
  l.push_back('\0');
  char frame[] = "camera";
  double scores[2] = {score, 0.0};
  fabl_idl_msg_Behavior b{};
  b.header.frame_id = frame;
  b.person_id = 1;
  b.label = l.data();
  b.class_index = 0;
  b.score = score;
  b.scores._buffer = scores;
  b.scores._length = b.scores._maximum = 2;
  dds_write(behaviors_, &b);
}

void CycloneIntruder::command(const std::string & command)
{
  std::vector<char> c(command.begin(), command.end());
  c.push_back('\0');
  fabl_idl_msg_BridgeCommand m{};
  m.command = c.data();
  dds_write(commands_, &m);
}

unsigned CycloneIntruder::matched_behaviors() const
{
  dds_publication_matched_status_t s{};
  dds_get_publication_matched_status(behaviors_, &s);
  return s.current_count;
}

unsigned CycloneIntruder::matched_commands() const
{
  dds_publication_matched_status_t s{};
  dds_get_publication_matched_status(commands_, &s);
  return s.current_count;
}

}  // namespace fabl_workspace_test
