#pragma once
/// @file replay_output.hpp
/// fabl_replay's writer: skeleton frames published in the form a tracker would publish them
/// (fabl_replay --as skeletons | markers | tf).

#include <string>
#include <vector>

#include "fabl_dds_node/dds_participant.hpp"
#include "fabl_dds_node/tracker_input.hpp"
#include "fabl_idl/msg/SkeletonArray.h"

namespace fabl_dds_node
{

class ReplayOutput
{
public:
  /// @param form skeletons, markers (the Azure Kinect driver's, from a recording in @p layout, which
  ///   azure_kinect_32 must map onto) or tf (an OpenNI tracker's frames; @p layout must be openni15).
  /// @param topic empty: the form's conventional topic. @throws fabl_core::ConfigError naming what is wrong.
  ReplayOutput(DdsParticipant & dds, const std::string & form, const std::string & topic,
    const fabl_core::JointLayout & layout, const TopicQos & qos, const std::string & camera_frame);

  /// Publishes one frame (all persons); false when the writer refused it.
  bool write(const fabl_idl::msg::SkeletonArray & frame);
  eprosima::fastdds::dds::DataWriter & writer() {return *writer_;}
  const std::string & topic() const {return topic_;}

private:
  InputKind kind_;
  std::string topic_, camera_frame_;
  std::vector<int> azure_sources_;
  eprosima::fastdds::dds::DataWriter * writer_{nullptr};
};

/// "skeletons", "markers" or "tf" as the input kind the node reads it with.
InputKind replay_form(const std::string & form);

}  // namespace fabl_dds_node
