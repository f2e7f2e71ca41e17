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
#include <stdexcept>
#include <string>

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

template <class T>
class Writer {
 public:
  explicit Writer(fdds::DataWriter* writer) : writer_(writer) {}
  /// Publishes; false when Fast DDS refused the sample.
  bool write(const T& sample) { return writer_->write(const_cast<T*>(&sample)); }
  [[nodiscard]] int matched() const {
    fdds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count;
  }
  /// Waits until at least `count` readers matched; false on timeout.
  bool wait_for_readers(int count, std::chrono::milliseconds timeout) const;

 private:
  fdds::DataWriter* writer_;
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

class Node {
 public:
  explicit Node(const NodeOptions& options);
  ~Node();
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  template <class T, class PubSubType>
  Writer<T> writer(const std::string& topic, const TopicQos& qos) {
    return Writer<T>(create_writer(topic, register_type<PubSubType>(), qos));
  }

  template <class T, class PubSubType>
  void reader(const std::string& topic, const TopicQos& qos, typename Reader<T>::Handler handler) {
    auto listener = std::make_unique<Reader<T>>(std::move(handler));
    create_reader(topic, register_type<PubSubType>(), qos, listener.get());
    listeners_.push_back(std::move(listener));
  }

  [[nodiscard]] int domain() const { return domain_; }
  /// Other participants discovered on the domain now (SPDP: even those
  /// whose services this one cannot see, such as secured ones).
  [[nodiscard]] int participants_seen() const { return watch_.seen.load(); }
  /// Participants DDS Security refused since this one started.
  [[nodiscard]] int participants_refused() const { return watch_.refused.load(); }

 private:
  template <class PubSubType>
  std::string register_type() {
    fdds::TypeSupport type(new PubSubType());
    const std::string name = type.get_type_name();
    std::lock_guard lock(mutex_);
    if (!types_.count(name)) {
      type.register_type(participant_);
      types_[name] = type;
    }
    return name;
  }
  fdds::Topic* topic(const std::string& name, const std::string& type);
  /// Why an entity may have been refused, for the error ("" without security).
  [[nodiscard]] std::string refusal_hint(const std::string& verb) const;
  fdds::DataWriter* create_writer(const std::string& topic, const std::string& type, const TopicQos& qos);
  void create_reader(const std::string& topic, const std::string& type, const TopicQos& qos,
                     fdds::DataReaderListener* listener);

  // Counts what discovery and authentication report; logs refusals.
  struct ParticipantWatch final : fdds::DomainParticipantListener {
    void on_participant_discovery(fdds::DomainParticipant*,
                                  eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
    void onParticipantAuthentication(fdds::DomainParticipant*,
                                     eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override;
    std::atomic<int> seen{0}, refused{0};
    bool log = false;
    std::string name;
  };

  int domain_;
  ParticipantWatch watch_;
  bool secured_ = false;  ///< DDS Security on: a refused entity is access control's doing
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, fdds::TypeSupport> types_;
  std::map<std::string, fdds::Topic*> topics_;
  std::vector<std::unique_ptr<fdds::DataReaderListener>> listeners_;
};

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
