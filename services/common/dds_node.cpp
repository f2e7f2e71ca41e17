#include "dds_node.hpp"

#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <sstream>
#include <thread>

#include "security_check.hpp"

namespace uavplan::dds {

namespace {
using eprosima::fastrtps::types::ReturnCode_t;

// The XML profiles of one process: loaded once, whichever node asks first.
void load_profile_once(const std::string& profile) {
  static std::mutex mutex;
  static std::string loaded;
  std::lock_guard lock(mutex);
  if (loaded == profile) return;
  if (!loaded.empty()) throw DdsConfigError("one process can use one DDS profile; already loaded " + loaded);
  if (profile.empty())
    throw DdsConfigError("no DDS profile given (--profile FILE); refusing Fast DDS's default, which multicasts");
  if (!std::filesystem::exists(profile)) throw DdsConfigError("DDS profile " + profile + " does not exist");
  if (fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(profile) != ReturnCode_t::RETCODE_OK)
    throw DdsConfigError("DDS profile " + profile + " could not be loaded (malformed XML?)");
  loaded = profile;
}
}  // namespace

Node::Node(const NodeOptions& options) : domain_(options.domain) {
  if (options.domain < 0 || options.domain > 232) throw DdsConfigError("--domain must be in 0..232");
  load_profile_once(options.profile);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // PARTICIPANT_QOS_DEFAULT is what makes the profile apply: copying the
  // factory default QoS first would silently ignore it.
  const auto domain = static_cast<fdds::DomainId_t>(options.domain);
  // The profile's properties, checked first: Fast DDS would only say
  // "cannot create participant" for a bad security file.
  eprosima::fastrtps::ParticipantAttributes attributes;
  if (options.participant_profile.empty())
    eprosima::fastrtps::xmlparser::XMLProfileManager::getDefaultParticipantAttributes(attributes);
  else if (eprosima::fastrtps::xmlparser::XMLProfileManager::fillParticipantAttributes(
               options.participant_profile, attributes, false) != eprosima::fastrtps::xmlparser::XMLP_ret::XML_OK)
    throw DdsConfigError(options.profile + " has no participant profile " + options.participant_profile);
  check_security_files(attributes.rtps.properties);
  secured_ = has_security(attributes.rtps.properties);
  watch_.log = options.log_security_events;
  watch_.name = options.name;
  // The listener only for discovery and authentication: StatusMask::none()
  // leaves every data callback with the readers' own listeners.
  participant_ =
      options.participant_profile.empty()
          ? factory->create_participant(domain, fdds::PARTICIPANT_QOS_DEFAULT, &watch_, fdds::StatusMask::none())
          : factory->create_participant_with_profile(domain, options.participant_profile, &watch_,
                                                     fdds::StatusMask::none());
  if (!participant_)
    throw DdsError("cannot create a DDS participant on domain " + std::to_string(options.domain) + " from " +
                   options.profile +
                   (options.participant_profile.empty() ? "" : " (profile " + options.participant_profile + ")") +
                   ": Fast DDS's own log line above says why (an address not on this host, a port in use, "
                   "or a security file)");
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) throw DdsError("cannot create a publisher or subscriber");
}

void Node::ParticipantWatch::on_participant_discovery(fdds::DomainParticipant*,
                                                      eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) {
  using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
  if (info.status == Status::DISCOVERED_PARTICIPANT) ++seen;
  if (info.status == Status::REMOVED_PARTICIPANT || info.status == Status::DROPPED_PARTICIPANT) --seen;
}

void Node::ParticipantWatch::onParticipantAuthentication(
    fdds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) {
  if (info.status != eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::UNAUTHORIZED_PARTICIPANT) return;
  ++refused;
  if (!log) return;
  std::ostringstream guid;
  guid << info.guid.guidPrefix;
  spdlog::warn(
      "DDS Security: '{}' refused participant {}: its authentication failed (no certificate, one of "
      "another CA, an expired one, or a key that is not its own)",
      name, guid.str());
}

Node::~Node() {
  if (!participant_) return;
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

std::string Node::refusal_hint(const std::string& verb) const {
  return secured_ ? ": DDS access control refused it (this identity's permissions do not let it " + verb + " it)" : "";
}

fdds::Topic* Node::topic(const std::string& name, const std::string& type) {
  std::lock_guard lock(mutex_);
  if (auto it = topics_.find(name); it != topics_.end()) return it->second;
  fdds::Topic* t = participant_->create_topic(name, type, fdds::TOPIC_QOS_DEFAULT);
  if (!t) throw DdsError("cannot create topic " + name + refusal_hint("use"));
  topics_[name] = t;
  return t;
}

namespace {
template <class Qos>
void apply(Qos& q, const TopicQos& qos) {
  q.reliability().kind = qos.reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  q.durability().kind = qos.transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = qos.depth;
  // Off: data sharing between processes can drop a sample written right
  // after matching; the shared-memory transport has no such trap.
  q.data_sharing().off();
}
}  // namespace

fdds::DataWriter* Node::create_writer(const std::string& name, const std::string& type, const TopicQos& qos) {
  fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
  apply(q, qos);
  q.publish_mode().kind = qos.large ? fdds::ASYNCHRONOUS_PUBLISH_MODE : fdds::SYNCHRONOUS_PUBLISH_MODE;
  fdds::DataWriter* w = publisher_->create_datawriter(topic(name, type), q);
  if (!w) throw DdsError("cannot create a writer on " + name + refusal_hint("publish"));
  return w;
}

void Node::create_reader(const std::string& name, const std::string& type, const TopicQos& qos,
                         fdds::DataReaderListener* listener) {
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  apply(q, qos);
  if (!subscriber_->create_datareader(topic(name, type), q, listener))
    throw DdsError("cannot create a reader on " + name + refusal_hint("subscribe to"));
}

}  // namespace uavplan::dds
