#include "dsaa/runtime/participant.hpp"

#include <fastrtps/xmlparser/XMLProfileManager.h>

namespace dsaa::runtime {

using namespace eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

std::string topic_counter_name(const std::string& topic) {
  std::string s = topic;
  if (s.rfind("dsaa/", 0) == 0) s = s.substr(5);
  for (auto& c : s)
    if (c == '/') c = '.';
  return s;
}

Participant::Participant(const std::string& name, int domain_id, const std::string& qos_file,
                         const std::string& participant_profile)
    : name_(name), domain_id_(domain_id) {
  auto* factory = DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(qos_file) != ReturnCode_t::RETCODE_OK)
    throw DdsError("cannot load QoS profiles from '" + qos_file + "'");
  DomainParticipantQos pqos = factory->get_default_participant_qos();
  if (!participant_profile.empty() &&
      factory->get_participant_qos_from_profile(participant_profile, pqos) != ReturnCode_t::RETCODE_OK)
    throw DdsError("participant QoS profile '" + participant_profile + "' not found in '" + qos_file + "'");
  pqos.name(name);
  participant_ = factory->create_participant(domain_id, pqos);
  if (!participant_) throw DdsError("cannot create DDS participant on domain " + std::to_string(domain_id));
  publisher_ = participant_->create_publisher(PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) throw DdsError("cannot create DDS publisher/subscriber");
}

Participant::~Participant() {
  if (!participant_) return;
  participant_->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

Topic* Participant::topic_for(const std::string& topic, TypeSupport type) {
  std::lock_guard<std::mutex> l(m_);
  auto it = topics_.find(topic);
  if (it != topics_.end()) {
    if (it->second->get_type_name() != type.get_type_name())
      throw DdsError("topic '" + topic + "' already used with type " + it->second->get_type_name());
    return it->second;
  }
  if (participant_->find_type(type.get_type_name()).empty() && type.register_type(participant_) != ReturnCode_t::RETCODE_OK)
    throw DdsError("cannot register type " + type.get_type_name());
  Topic* t = participant_->create_topic(topic, type.get_type_name(), TOPIC_QOS_DEFAULT);
  if (!t) throw DdsError("cannot create topic '" + topic + "'");
  topics_[topic] = t;
  return t;
}

}  // namespace dsaa::runtime
