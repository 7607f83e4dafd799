#include "fabl_dds_node/replay_output.hpp"

#include "fabl_core/errors.hpp"
#include "fabl_idl/msg/SkeletonArrayPubSubTypes.h"
#include "tf2_msgs/msg/TFMessagePubSubTypes.h"
#include "visualization_msgs/msg/MarkerArrayPubSubTypes.h"

namespace fabl_dds_node
{

InputKind replay_form(const std::string & form)
{
  if (form == "skeletons") {return InputKind::skeletons;}
  if (form == "markers") {return InputKind::azure_kinect_markers;}
  if (form == "tf") {return InputKind::openni_tf;}
  throw fabl_core::ConfigError("--as: '" + form + "' is not skeletons, markers or tf");
}

ReplayOutput::ReplayOutput(DdsParticipant & dds, const std::string & form, const std::string & topic,
  const fabl_core::JointLayout & layout, const TopicQos & qos, const std::string & camera_frame)
: kind_(replay_form(form)), topic_(topic.empty() ? conventional_topic(kind_) : topic), camera_frame_(camera_frame)
{
  switch (kind_) {
    case InputKind::skeletons:
      writer_ = &dds.writer(topic_, type_support<fabl_idl::msg::SkeletonArrayPubSubType>(), qos);
      break;
    case InputKind::azure_kinect_markers: {
        const auto azure = fabl_core::find_joint_layout("azure_kinect_32", tracker_layout_dirs());
        try {
          azure_sources_ = azure_joint_sources(azure, layout);
        } catch (const fabl_core::InvalidInput & e) {
          throw fabl_core::ConfigError("--as markers: the recording's layout " + layout.name +
                  " cannot be played as Azure Kinect joints: " + e.what());
        }
        writer_ = &dds.writer(topic_, type_support<visualization_msgs::msg::MarkerArrayPubSubType>(), qos);
        break;
      }
    case InputKind::openni_tf:
      if (layout.name != "openni15") {
        throw fabl_core::ConfigError("--as tf: OpenNI frames need a recording in openni15, not " + layout.name);
      }
      writer_ = &dds.writer(topic_, type_support<tf2_msgs::msg::TFMessagePubSubType>(), qos);
      break;
  }
}

bool ReplayOutput::write(const fabl_idl::msg::SkeletonArray & frame)
{
  switch (kind_) {
    case InputKind::skeletons:
      return static_cast<bool>(writer_->write(const_cast<fabl_idl::msg::SkeletonArray *>(&frame)));
    case InputKind::azure_kinect_markers: {
        // The driver publishes every body of a frame in one array, in the depth camera's frame.
        visualization_msgs::msg::MarkerArray m;
        for (auto s : frame.skeletons()) {
          if (!camera_frame_.empty()) {s.header().frame_id(camera_frame_);}
          append_as_markers(s, azure_sources_, m);
        }
        return static_cast<bool>(writer_->write(&m));
      }
    case InputKind::openni_tf: {
        tf2_msgs::msg::TFMessage m;
        for (const auto & s : frame.skeletons()) {
          append_as_tf(s, camera_frame_.empty() ? s.header().frame_id() : camera_frame_, m);
        }
        return static_cast<bool>(writer_->write(&m));
      }
  }
  return false;
}

}  // namespace fabl_dds_node
