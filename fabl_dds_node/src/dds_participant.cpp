#include "fabl_dds_node/dds_participant.hpp"

#include <utility>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include "fabl_core/errors.hpp"

namespace fabl_dds_node
{

namespace dds = eprosima::fastdds::dds;

template<typename T>
T & DdsParticipant::check(T * entity, const std::string & what) const
{
  if (!entity) {throw fabl_core::FablError(owner_ + ": Fast DDS could not create the " + what);}
  return *entity;
}

DdsParticipant::DdsParticipant(const ParticipantOptions & options, std::string owner, Graph graph)
: owner_(std::move(owner))
{
  participant_ = create_participant(options);
  try {
    publisher_ = &check(participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT), "publisher");
    subscriber_ = &check(participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT), "subscriber");
    if (graph == Graph::announce) {graph_ = std::make_unique<RosGraphNode>(participant_, options.node);}
  } catch (...) {
    release();
    throw;
  }
}

DdsParticipant::~DdsParticipant() {release();}

void DdsParticipant::release()
{
  if (!participant_) {return;}
  delete_readers();
  graph_.reset();   // leaves the graph while its writer still exists
  participant_->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  participant_ = nullptr;
}

void DdsParticipant::delete_readers()
{
  if (!subscriber_) {return;}
  std::vector<dds::DataReader *> readers;
  subscriber_->get_datareaders(readers);
  for (auto * r : readers) {
    if (graph_) {graph_->remove(r);}
    subscriber_->delete_datareader(r);
  }
}

dds::Topic & DdsParticipant::topic(const std::string & ros_name, const dds::TypeSupport & type)
{
  const std::string dds_name = dds_topic_name(ros_name);
  const auto found = topics_.find(dds_name);
  if (found != topics_.end()) {
    if (found->second->get_type_name() != type.get_type_name()) {
      throw fabl_core::FablError(owner_ + ": topic " + dds_name + " is of type " + found->second->get_type_name() +
        ", not " + type.get_type_name());
    }
    return *found->second;
  }
  if (types_.find(type.get_type_name()) == types_.end()) {
    dds::TypeSupport registered = type;
    if (registered.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      throw fabl_core::FablError(owner_ + ": Fast DDS could not register type " + type.get_type_name());
    }
    types_.emplace(type.get_type_name(), registered);
  }
  auto & t = check(participant_->create_topic(dds_name, type.get_type_name(), dds::TOPIC_QOS_DEFAULT), "topic " + dds_name);
  topics_.emplace(dds_name, &t);
  return t;
}

dds::DataWriter & DdsParticipant::writer(const std::string & ros_name, const dds::TypeSupport & type, const TopicQos & qos)
{
  auto & w = check(publisher_->create_datawriter(&topic(ros_name, type), writer_qos(*publisher_, qos)), "writer of " + ros_name);
  if (graph_) {graph_->add(&w);}
  return w;
}

dds::DataReader & DdsParticipant::reader(
  const std::string & ros_name, const dds::TypeSupport & type, const TopicQos & qos, dds::DataReaderListener * listener,
  const dds::StatusMask & mask)
{
  auto & r = check(subscriber_->create_datareader(&topic(ros_name, type), reader_qos(*subscriber_, qos), listener, mask),
      "reader of " + ros_name);
  if (graph_) {graph_->add(&r);}
  return r;
}

}  // namespace fabl_dds_node
