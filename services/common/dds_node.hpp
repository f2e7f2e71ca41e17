#pragma once
// A DDS participant and typed readers/writers on it: the only place that
// talks to the Fast DDS API, so that services stay thin.
//
// The participant is always created from the XML profile the caller names
// (PARTICIPANT_QOS_DEFAULT after loading it); without one we refuse to start
// rather than fall back to Fast DDS's default, which multicasts on every
// interface.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <shared_mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace uavplan::dds {

namespace fdds = eprosima::fastdds::dds;

/// How a topic behaves; docs/topics.md says which topic uses which and why.
struct TopicQos {
  bool reliable = true;
  bool transient_local = false;  ///< late joiners get the last `depth` samples
  int depth = 16;                ///< KEEP_LAST depth
  /// Asynchronous publishing, for samples that may exceed one datagram (a
  /// world with a terrain grid, a long convergence curve): Fast DDS can only
  /// fragment those in the background. Small samples go synchronously, which
  /// saves a hop through the publishing thread on every write.
  bool large = false;
};

struct NodeOptions {
  int domain = 0;
  std::string profile;  ///< Fast DDS XML profile file (required)
  std::string name;     ///< participant name, for logs and discovery tools
  /// A participant profile of that file by name (a discovery server's);
  /// empty: the file's default profile.
  std::string participant_profile;
  /// Log (spdlog) every participant DDS Security refused: the services do,
  /// so that a refusal is never silent; a client keeps its one line.
  bool log_security_events = false;
};

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The DDS set-up the user gave is wrong: a profile, a domain id, a
/// security file (expired, another CA's, a key that is not the
/// certificate's, a grant out of date). Exit code 2 in every command, as
/// any other bad input; a DdsError otherwise is the running system's (4).
class DdsConfigError : public DdsError {
 public:
  using DdsError::DdsError;
};

class Node;

namespace detail {
/// One writer of a Node. The Fast DDS writer behind it is replaced when the
/// node joins the domain again (Node: "after a stall"); Writer<T> handles
/// keep pointing here.
struct WriterSlot {
  std::string topic;
  std::string type;
  TopicQos qos;
  fdds::DataWriter* writer = nullptr;
};
}  // namespace detail

template <class T>
class Writer {
 public:
  Writer(Node& node, detail::WriterSlot* slot) : node_(&node), slot_(slot) {}
  /// Publishes; false when Fast DDS refused the sample.
  bool write(const T& sample);
  [[nodiscard]] int matched() const;
  /// Waits until at least `count` readers matched; false on timeout.
  bool wait_for_readers(int count, std::chrono::milliseconds timeout) const;

 private:
  Node* node_;
  detail::WriterSlot* slot_;
};

/// Calls `on_sample(sample, info)` on Fast DDS's listener thread for each
/// valid sample: keep the handler short, or hand the work to a thread.
template <class T>
class Reader final : public fdds::DataReaderListener {
 public:
  using Handler = std::function<void(const T&, const fdds::SampleInfo&)>;
  explicit Reader(Handler handler) : handler_(std::move(handler)) {}

  void on_data_available(fdds::DataReader* reader) override {
    T sample;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
      if (info.valid_data) handler_(sample, info);
  }

 private:
  Handler handler_;
};

/// A participant of this process is never deleted while the process runs:
/// ~Node deletes its readers and writers and leaves the participant to
/// `exit_process`, which ends the process without a DDS goodbye. Its peers
/// then drop it when its lease (3 s) expires.
///
/// Why: Debian's Fast DDS 2.9.1 aborts a peer (PDP.cpp:1140,
/// check_remote_participant_liveliness) when a participant's goodbye (the
/// SPDP dispose that deleting it sends) is processed while that peer's lease
/// timer for it has already fired: the removal clears and pools the proxy
/// (ParticipantProxyData::clear keeps should_check_lease_duration), and the
/// timer callback, waiting on the PDP mutex, then finds its GUID unknown.
/// The wait grows with discovery traffic, so 16+ clients coming and going
/// hit it. A peer dropped by lease is removed by that same timer thread,
/// which cannot race with itself (docs/results.md, "Churn").
class Node {
 public:
  explicit Node(const NodeOptions& options);
  ~Node();
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  template <class T, class PubSubType>
  Writer<T> writer(const std::string& topic, const TopicQos& qos) {
    return Writer<T>(*this, add_writer(topic, register_type<PubSubType>(), qos));
  }

  template <class T, class PubSubType>
  void reader(const std::string& topic, const TopicQos& qos, typename Reader<T>::Handler handler) {
    auto listener = std::make_unique<Reader<T>>(std::move(handler));
    add_reader(topic, register_type<PubSubType>(), qos, listener.get());
    listeners_.push_back(std::move(listener));
  }

  /// Called after the node joined the domain again (after a stall): what the
  /// owner publishes latched (a world, the default planner) goes out again,
  /// the new writers' histories being empty.
  void on_rejoin(std::function<void()> republish);
  /// No more rejoins (nor their hooks) from here on: the owner calls it
  /// first thing in its destructor, before the writers its hooks use go.
  void stop_watching();

  [[nodiscard]] int domain() const { return domain_; }
  /// Other participants discovered on the domain now (SPDP: even those
  /// whose services this one cannot see, such as secured ones).
  [[nodiscard]] int participants_seen() const { return watch_.seen.load(); }
  /// Participants DDS Security refused since this one started.
  [[nodiscard]] int participants_refused() const { return watch_.refused.load(); }
  /// Of participants_seen, those that announce a DDS Security identity: a
  /// participant without security never hears from them.
  [[nodiscard]] int secured_participants_seen() const { return watch_.secured.load(); }
  /// This participant runs DDS Security (its profile says so).
  [[nodiscard]] bool secured() const { return secured_; }
  /// How often this node joined the domain again after a stall.
  [[nodiscard]] int rejoins() const { return rejoins_.load(); }
  /// When (wall clock, ms) the last rejoin made this node's readers (0:
  /// never rejoined). A sample written before it that a reader gets is the
  /// writer's history replayed to the new reader: it may have come before.
  [[nodiscard]] std::uint64_t rejoined_ms() const { return rejoined_ms_.load(); }

  /// Writers matched by this node's reader of `topic` now (0 without one).
  [[nodiscard]] int writers_matched(const std::string& topic);

  // For Writer<T>: the writer behind `slot`, shared-locked against a rejoin.
  bool write(detail::WriterSlot* slot, void* sample);
  int matched(detail::WriterSlot* slot);

 private:
  struct Participant {
    fdds::DomainParticipant* participant = nullptr;
    fdds::Publisher* publisher = nullptr;
    fdds::Subscriber* subscriber = nullptr;
    std::map<std::string, fdds::Topic*> topics;
  };
  struct ReaderSlot {
    std::string topic;
    std::string type;
    TopicQos qos;
    fdds::DataReaderListener* listener = nullptr;
  };

  template <class PubSubType>
  std::string register_type() {
    fdds::TypeSupport type(new PubSubType());
    const std::string name = type.get_type_name();
    std::lock_guard lock(mutex_);
    if (!types_.count(name)) {
      type.register_type(current_.participant);
      types_[name] = type;
    }
    return name;
  }
  /// A participant from the options' profile, with its publisher and
  /// subscriber, and the types registered so far.
  Participant join();
  fdds::Topic* topic(Participant& p, const std::string& name, const std::string& type);
  /// Why an entity may have been refused, for the error ("" without security).
  [[nodiscard]] std::string refusal_hint(const std::string& verb) const;
  detail::WriterSlot* add_writer(const std::string& topic, const std::string& type, const TopicQos& qos);
  void add_reader(const std::string& topic, const std::string& type, const TopicQos& qos,
                  fdds::DataReaderListener* listener);
  fdds::DataWriter* create_writer(Participant& p, const detail::WriterSlot& slot);
  void create_reader(Participant& p, const ReaderSlot& slot);
  /// After a stall longer than the lease, the peers dropped this participant
  /// while it kept its proxies of them: Fast DDS 2.9 then never sends its
  /// endpoints to them again (the ones they had acknowledged before), and the
  /// two never match. So the node joins again as a new participant, with
  /// every reader and writer, and parks the old one (no goodbye: see above).
  void rejoin(std::chrono::steady_clock::duration stalled);
  void watch_for_stalls();

  // Counts what discovery and authentication report; logs refusals.
  struct ParticipantWatch final : fdds::DomainParticipantListener {
    void on_participant_discovery(fdds::DomainParticipant*,
                                  eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
    void onParticipantAuthentication(fdds::DomainParticipant*,
                                     eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override;
    void reset();
    std::atomic<int> seen{0}, refused{0}, secured{0};
    std::mutex mutex;
    std::set<std::string> secured_guids;  ///< the seen that announce an identity token
    bool log = false;
    std::string name;
  };

  NodeOptions options_;
  int domain_;
  ParticipantWatch watch_;
  bool secured_ = false;  ///< DDS Security on: a refused entity is access control's doing
  std::mutex mutex_;      ///< types_, slots, hooks
  Participant current_;
  std::vector<fdds::DomainParticipant*> parked_;  ///< left by rejoins, without endpoints, until the process ends
  std::map<std::string, fdds::TypeSupport> types_;
  std::vector<std::unique_ptr<detail::WriterSlot>> writers_;
  std::vector<ReaderSlot> readers_;
  std::vector<std::unique_ptr<fdds::DataReaderListener>> listeners_;
  std::vector<std::function<void()>> rejoin_hooks_;
  std::shared_mutex swap_;  ///< shared by writes, unique while a rejoin swaps the writers
  std::atomic<int> rejoins_{0};
  std::atomic<std::uint64_t> rejoined_ms_{0};
  std::chrono::steady_clock::duration stall_limit_{};  ///< a stall past it makes the node rejoin (0: never)
  std::atomic<bool> stop_{false};
  std::thread watchdog_;
};

/// Ends the process with `code` without deleting its participants (no DDS
/// goodbye: see Node). Flushes stdio first. Every program that made a Node
/// ends through here, never by returning from main (static destructors
/// would delete the participants).
[[noreturn]] void exit_process(int code);

template <class T>
bool Writer<T>::write(const T& sample) {
  return node_->write(slot_, const_cast<T*>(&sample));
}

template <class T>
int Writer<T>::matched() const {
  return node_->matched(slot_);
}

template <class T>
bool Writer<T>::wait_for_readers(int count, std::chrono::milliseconds timeout) const {
  const auto give_up = std::chrono::steady_clock::now() + timeout;
  while (matched() < count) {
    if (std::chrono::steady_clock::now() >= give_up) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

}  // namespace uavplan::dds
