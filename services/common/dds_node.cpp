#include "dds_node.hpp"

#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <thread>

#include "security_check.hpp"
#include "service_main.hpp"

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

Node::Node(const NodeOptions& options) : options_(options), domain_(options.domain) {
  if (options.domain < 0 || options.domain > 232) throw DdsConfigError("--domain must be in 0..232");
  load_profile_once(options.profile);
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
  current_ = join();
  // A stall of 3/4 of the lease: the peers may drop this participant (its
  // last announcement can be half a second older than the stall).
  const auto& lease = current_.participant->get_qos().wire_protocol().builtin.discovery_config.leaseDuration;
  if (lease != eprosima::fastrtps::c_TimeInfinite && lease.seconds > 0)
    stall_limit_ = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(0.75 * (lease.seconds + lease.nanosec * 1e-9)));
  if (stall_limit_ > std::chrono::steady_clock::duration::zero())
    watchdog_ = std::thread([this] { watch_for_stalls(); });
}

Node::Participant Node::join() {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  const auto domain = static_cast<fdds::DomainId_t>(options_.domain);
  Participant p;
  // PARTICIPANT_QOS_DEFAULT is what makes the profile apply: copying the
  // factory default QoS first would silently ignore it. The listener only
  // for discovery and authentication: StatusMask::none() leaves every data
  // callback with the readers' own listeners.
  p.participant =
      options_.participant_profile.empty()
          ? factory->create_participant(domain, fdds::PARTICIPANT_QOS_DEFAULT, &watch_, fdds::StatusMask::none())
          : factory->create_participant_with_profile(domain, options_.participant_profile, &watch_,
                                                     fdds::StatusMask::none());
  if (!p.participant)
    throw DdsError("cannot create a DDS participant on domain " + std::to_string(options_.domain) + " from " +
                   options_.profile +
                   (options_.participant_profile.empty() ? "" : " (profile " + options_.participant_profile + ")") +
                   ": Fast DDS's own log line above says why (an address not on this host, a port in use, "
                   "or a security file)");
  p.publisher = p.participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  p.subscriber = p.participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!p.publisher || !p.subscriber) throw DdsError("cannot create a publisher or subscriber");
  for (auto& [name, type] : types_) type.register_type(p.participant);
  return p;
}

void Node::ParticipantWatch::on_participant_discovery(fdds::DomainParticipant*,
                                                      eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) {
  using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
  std::ostringstream guid;
  guid << info.info.m_guid;
  std::lock_guard lock(mutex);
  if (info.status == Status::DISCOVERED_PARTICIPANT) {
    ++seen;
    // An identity token in its announcement: it authenticates (DDS Security).
    if (!info.info.identity_token_.class_id().empty() && secured_guids.insert(guid.str()).second) ++secured;
  }
  if (info.status == Status::REMOVED_PARTICIPANT || info.status == Status::DROPPED_PARTICIPANT) {
    --seen;
    if (secured_guids.erase(guid.str())) --secured;
  }
}

void Node::ParticipantWatch::reset() {
  std::lock_guard lock(mutex);
  seen = 0;
  secured = 0;
  secured_guids.clear();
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

void Node::stop_watching() {
  stop_ = true;
  if (watchdog_.joinable()) watchdog_.join();
}

Node::~Node() {
  stop_watching();
  if (!current_.participant) return;
  // No listener of ours runs after this: set_listener waits for a callback
  // in progress, and deleting a reader for its own. The participant stays,
  // without endpoints, until exit_process.
  current_.participant->set_listener(nullptr);
  current_.participant->delete_contained_entities();
}

void Node::on_rejoin(std::function<void()> republish) {
  std::lock_guard lock(mutex_);
  rejoin_hooks_.push_back(std::move(republish));
}

bool Node::write(detail::WriterSlot* slot, void* sample) {
  std::shared_lock lock(swap_);
  return slot->writer->write(sample);
}

int Node::matched(detail::WriterSlot* slot) {
  std::shared_lock lock(swap_);
  fdds::PublicationMatchedStatus status;
  slot->writer->get_publication_matched_status(status);
  return status.current_count;
}

int Node::writers_matched(const std::string& topic) {
  std::lock_guard lock(mutex_);  // against a rejoin replacing the readers
  fdds::DataReader* reader = current_.subscriber->lookup_datareader(topic);
  if (!reader) return 0;
  fdds::SubscriptionMatchedStatus status;
  reader->get_subscription_matched_status(status);
  return status.current_count;
}

void Node::watch_for_stalls() {
  auto last = std::chrono::steady_clock::now();
  while (!stop_) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const auto now = std::chrono::steady_clock::now();
    const auto gap = now - last;
    last = now;
    if (gap > stall_limit_ && !stop_) {
      rejoin(gap);
      last = std::chrono::steady_clock::now();
    }
  }
}

void Node::rejoin(std::chrono::steady_clock::duration stalled) {
  spdlog::warn(
      "'{}' did not run for {} ms, most of its DDS lease: its peers may have dropped it; joining the domain again as "
      "a new participant",
      options_.name, std::chrono::duration_cast<std::chrono::milliseconds>(stalled).count());
  Participant old;
  std::vector<fdds::DataWriter*> old_writers;
  std::vector<std::function<void()>> hooks;
  try {
    std::lock_guard lock(mutex_);
    old = current_;
    // The old readers go first (their callbacks finish; none starts), so
    // that a sample is never handled twice by both; what the peers sent
    // meanwhile comes again from their TRANSIENT_LOCAL histories.
    old.participant->set_listener(nullptr);
    std::vector<fdds::DataReader*> readers;
    old.subscriber->get_datareaders(readers);
    for (auto* r : readers) old.subscriber->delete_datareader(r);
    rejoined_ms_ = now_ms();  // every sample the old readers took was written before this
    watch_.reset();
    current_ = join();
    for (const auto& slot : readers_) create_reader(current_, slot);
    std::vector<fdds::DataWriter*> fresh;
    for (const auto& slot : writers_) fresh.push_back(create_writer(current_, *slot));
    {
      std::unique_lock swap(swap_);  // no write is under way on an old writer after this
      for (std::size_t i = 0; i < writers_.size(); ++i) {
        old_writers.push_back(writers_[i]->writer);
        writers_[i]->writer = fresh[i];
      }
    }
    for (auto* w : old_writers) old.publisher->delete_datawriter(w);
    parked_.push_back(old.participant);
    hooks = rejoin_hooks_;
  } catch (const std::exception& e) {
    spdlog::error("'{}' could not join the domain again: {}", options_.name, e.what());
    return;
  }
  ++rejoins_;
  for (const auto& hook : hooks) hook();
}

void exit_process(int code) {
  std::fflush(nullptr);
  std::_Exit(code);
}

std::string Node::refusal_hint(const std::string& verb) const {
  return secured_ ? ": DDS access control refused it (this identity's permissions do not let it " + verb + " it)" : "";
}

fdds::Topic* Node::topic(Participant& p, const std::string& name, const std::string& type) {
  if (auto it = p.topics.find(name); it != p.topics.end()) return it->second;
  fdds::Topic* t = p.participant->create_topic(name, type, fdds::TOPIC_QOS_DEFAULT);
  if (!t) throw DdsError("cannot create topic " + name + refusal_hint("use"));
  p.topics[name] = t;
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

fdds::DataWriter* Node::create_writer(Participant& p, const detail::WriterSlot& slot) {
  fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
  apply(q, slot.qos);
  q.publish_mode().kind = slot.qos.large ? fdds::ASYNCHRONOUS_PUBLISH_MODE : fdds::SYNCHRONOUS_PUBLISH_MODE;
  fdds::DataWriter* w = p.publisher->create_datawriter(topic(p, slot.topic, slot.type), q);
  if (!w) throw DdsError("cannot create a writer on " + slot.topic + refusal_hint("publish"));
  return w;
}

void Node::create_reader(Participant& p, const ReaderSlot& slot) {
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  apply(q, slot.qos);
  if (!p.subscriber->create_datareader(topic(p, slot.topic, slot.type), q, slot.listener))
    throw DdsError("cannot create a reader on " + slot.topic + refusal_hint("subscribe to"));
}

detail::WriterSlot* Node::add_writer(const std::string& topic, const std::string& type, const TopicQos& qos) {
  std::lock_guard lock(mutex_);
  auto slot = std::make_unique<detail::WriterSlot>(detail::WriterSlot{topic, type, qos, nullptr});
  slot->writer = create_writer(current_, *slot);
  writers_.push_back(std::move(slot));
  return writers_.back().get();
}

void Node::add_reader(const std::string& topic, const std::string& type, const TopicQos& qos,
                      fdds::DataReaderListener* listener) {
  std::lock_guard lock(mutex_);
  ReaderSlot slot{topic, type, qos, listener};
  create_reader(current_, slot);
  readers_.push_back(std::move(slot));
}

}  // namespace uavplan::dds
