// fuzzynav-ros2-raw: a Fast DDS participant that moves raw CDR payloads under any topic and type
// name, knowing nothing of the types (issue 19: the ROS 2 profile checked by implementations
// nobody here wrote). The payloads are encoded and decoded elsewhere (tests/ros2_wire, with
// @foxglove/rosmsg2-serialization); this tool only puts them on the wire or takes them off it,
// 4-byte encapsulation header included.
//
//   write: waits (bounded) for a matching reader, then writes the bytes of --file N times,
//          --period-ms apart (several --file: all of them, in order, every period: a burst,
//          as a sonar ring's Range messages come);
//   read:  writes every received payload to OUT/000.cdr, 001.cdr, ... until --count arrived
//          (with --until-idle-s S: and then until S s pass without a sample, e.g. once the
//          writer's process stopped).
//
// The participant starts from the default participant profile of --qos-file (as fuzzynavd's
// Fast DDS backend does) with its shared-memory transports dropped: user data goes over UDP on
// loopback, as between hosts. Endpoints: the rmw profiles (keep last, volatile), data sharing
// off, payloads sized per sample. No type information is sent: matching is by type name, as
// with ROS 2's rmw implementations. Exit 0: done; 1: no reader matched, or too few samples in
// time, or a DDS error (with a message on stderr). Not installed.
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
using Clock = std::chrono::steady_clock;

// Payloads up to this size (a ROS message of fuzzynav's is at most a few kB).
constexpr std::uint32_t kMaxPayload = 64 * 1024;
constexpr std::size_t kEncapsulationSize = 4;

// One sample: the serialized payload as it travels, encapsulation header first.
struct RawSample {
  std::vector<unsigned char> bytes;
};

// A type that is only a name: serialize and deserialize copy bytes, no key.
class RawType final : public dds::TopicDataType {
 public:
  explicit RawType(const std::string& name) {
    setName(name.c_str());
    m_typeSize = kMaxPayload;
    m_isGetKeyDefined = false;
    auto_fill_type_information(false);  // no TypeInformation/TypeObject: matched by name
    auto_fill_type_object(false);
  }

  bool serialize(void* data, rtps::SerializedPayload_t* payload) override {
    const auto& s = *static_cast<const RawSample*>(data);
    if (s.bytes.size() < kEncapsulationSize || s.bytes.size() > payload->max_size) {
      return false;
    }
    std::memcpy(payload->data, s.bytes.data(), s.bytes.size());
    payload->length = static_cast<std::uint32_t>(s.bytes.size());
    // The header's second octet is the endianness flag (RTPS, 10: CDR_BE 0x0000, CDR_LE 0x0001,
    // PL_CDR_BE 0x0002, PL_CDR_LE 0x0003); Fast DDS keeps it beside the bytes too.
    payload->encapsulation = (s.bytes[1] & 1U) != 0 ? CDR_LE : CDR_BE;
    return true;
  }

  bool deserialize(rtps::SerializedPayload_t* payload, void* data) override {
    auto& s = *static_cast<RawSample*>(data);
    s.bytes.assign(payload->data, payload->data + payload->length);
    return true;
  }

  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    return
        [data] { return static_cast<std::uint32_t>(static_cast<RawSample*>(data)->bytes.size()); };
  }

  void* createData() override { return new RawSample(); }
  void deleteData(void* data) override { delete static_cast<RawSample*>(data); }
  bool getKey(void* /*data*/, rtps::InstanceHandle_t* /*handle*/, bool /*force_md5*/) override {
    return false;
  }
};

// What both subcommands name.
struct Common {
  std::string qos_file;
  int domain = 0;
  std::string topic;
  std::string type;
  bool reliable = false;
  bool best_effort = false;
  std::int32_t depth = 0;  // 0: the rmw default (10 reliable, 5 best effort)
};

void add_common(CLI::App& cmd, Common& c) {
  cmd.add_option("--qos-file", c.qos_file, "Fast DDS XML profiles (its default participant)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd.add_option("--domain", c.domain, "DDS domain id")->required()->check(CLI::Range(0, 232));
  cmd.add_option("--topic", c.topic, "DDS topic name, e.g. rt/robot1/cmd_vel")->required();
  cmd.add_option("--type", c.type, "DDS type name, e.g. geometry_msgs::msg::dds_::Twist_")
      ->required();
  auto* rel = cmd.add_flag("--reliable", c.reliable, "reliable (the rmw default profile)");
  auto* be = cmd.add_flag("--best-effort", c.best_effort, "best effort (rmw sensor data)");
  rel->excludes(be);
  cmd.add_option("--depth", c.depth, "keep-last depth (default: 10 reliable, 5 best effort)")
      ->check(CLI::Range(1, 1000));
}

// The QoS of both kinds of endpoint, as fuzzynavd's ROS 2 profile sets its own.
template <class Qos>
void apply_qos(Qos& q, const Common& c) {
  q.reliability().kind =
      c.reliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
  q.durability().kind = dds::VOLATILE_DURABILITY_QOS;
  q.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = c.depth > 0 ? c.depth : (c.reliable ? 10 : 5);
  q.data_sharing().off();
  q.endpoint().history_memory_policy = rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
}

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// A participant with one topic of the raw type; deletes what it made.
class Participant {
 public:
  explicit Participant(const Common& c) {
    if (!c.reliable && !c.best_effort) {
      throw std::runtime_error("give --reliable or --best-effort");
    }
    auto* factory = dds::DomainParticipantFactory::get_instance();
    // Fast DDS 2.9 applies a file's default participant profile only in load_profiles().
    if (factory->load_XML_profiles_file(c.qos_file) != ReturnCode_t::RETCODE_OK ||
        factory->load_profiles() != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error(c.qos_file + ": Fast DDS could not load the XML profiles");
    }
    dds::DomainParticipantQos pqos = factory->get_default_participant_qos();
    pqos.name("fuzzynav-ros2-raw");
    drop_shared_memory(pqos);
    participant_ = factory->create_participant(c.domain, pqos);
    if (participant_ == nullptr) {
      throw std::runtime_error("cannot create a participant on domain " + std::to_string(c.domain));
    }
    dds::TypeSupport type(new RawType(c.type));
    if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("cannot register type " + c.type);
    }
    topic_ = participant_->create_topic(c.topic, c.type, dds::TOPIC_QOS_DEFAULT);
    if (topic_ == nullptr) {
      throw std::runtime_error("cannot create topic " + c.topic);
    }
  }
  ~Participant() {
    (void)participant_->delete_contained_entities();
    (void)dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  [[nodiscard]] dds::DomainParticipant* get() const { return participant_; }
  [[nodiscard]] dds::Topic* topic() const { return topic_; }

 private:
  // UDPv4 only (the built-in set, or the profile's transports less shared memory).
  static void drop_shared_memory(dds::DomainParticipantQos& qos) {
    auto& t = qos.transport();
    if (t.use_builtin_transports) {
      t.use_builtin_transports = false;
      t.user_transports.push_back(
          std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
    }
    auto& user = t.user_transports;
    user.erase(std::remove_if(user.begin(), user.end(),
                              [](const auto& d) {
                                return std::dynamic_pointer_cast<
                                           eprosima::fastdds::rtps::SharedMemTransportDescriptor>(
                                           d) != nullptr;
                              }),
               user.end());
    if (user.empty()) {
      throw std::runtime_error("the QoS file's participant has no transport but shared memory");
    }
  }

  dds::DomainParticipant* participant_ = nullptr;
  dds::Topic* topic_ = nullptr;
};

std::vector<unsigned char> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw std::runtime_error(path + ": cannot open");
  }
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                   std::istreambuf_iterator<char>());
  if (bytes.size() < kEncapsulationSize || bytes.size() > kMaxPayload) {
    throw std::runtime_error(path + ": " + std::to_string(bytes.size()) +
                             " bytes; a payload is 4 (encapsulation) to " +
                             std::to_string(kMaxPayload) + " bytes");
  }
  return bytes;
}

struct WriteArgs {
  std::vector<std::string> files;
  std::uint32_t count = 1;
  std::uint32_t period_ms = 50;
  double wait_match_s = 10.0;
  double wait_ack_s = 10.0;
};

int write_samples(const Common& c, const WriteArgs& a) {
  std::vector<RawSample> samples;
  for (const std::string& f : a.files) {
    samples.push_back({read_bytes(f)});
  }
  Participant p(c);
  dds::Publisher* pub = p.get()->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  if (pub == nullptr) {
    throw std::runtime_error("cannot create a publisher");
  }
  dds::DataWriterQos q = pub->get_default_datawriter_qos();
  apply_qos(q, c);
  q.representation().m_value.clear();
  q.representation().m_value.push_back(dds::XCDR_DATA_REPRESENTATION);  // plain CDR, as rmw
  // A reader that learns of this writer late is told what to ask for soon (default: 3 s).
  q.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 100'000'000);
  dds::DataWriter* w = pub->create_datawriter(p.topic(), q);
  if (w == nullptr) {
    throw std::runtime_error("cannot create a data writer on " + c.topic);
  }

  const auto t0 = Clock::now();
  dds::PublicationMatchedStatus matched;
  while (w->get_publication_matched_status(matched) == ReturnCode_t::RETCODE_OK &&
         matched.current_count < 1) {
    if (seconds_since(t0) > a.wait_match_s) {
      std::fprintf(
          stderr, "fuzzynav-ros2-raw write: no reader of %s (%s, %s) matched within %.1f s\n",
          c.topic.c_str(), c.type.c_str(), c.reliable ? "reliable" : "best effort", a.wait_match_s);
      return 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const double match_s = seconds_since(t0);
  // A caller may wait for this line (the stream is flowing) before its next step.
  std::printf("fuzzynav-ros2-raw write: %s: a reader matched after %.2f s, writing\n",
              c.topic.c_str(), match_s);
  std::fflush(stdout);

  std::uint32_t refused = 0;
  auto next = Clock::now();
  for (std::uint32_t i = 0; i < a.count; ++i) {
    for (RawSample& s : samples) {
      if (!w->write(&s)) {
        ++refused;
      }
    }
    next += std::chrono::milliseconds(a.period_ms);
    if (i + 1 < a.count) {
      std::this_thread::sleep_until(next);
    }
  }
  bool acknowledged = true;
  if (c.reliable) {
    const auto whole = static_cast<std::int32_t>(a.wait_ack_s);
    const auto nanos = static_cast<std::uint32_t>((a.wait_ack_s - whole) * 1e9);
    acknowledged = w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(whole, nanos)) ==
                   ReturnCode_t::RETCODE_OK;
  }
  (void)w->get_publication_matched_status(matched);
  std::printf(
      "fuzzynav-ros2-raw write: %s: %u x %zu sample(s), matched after %.2f s, %d reader(s) at "
      "the end%s%s\n",
      c.topic.c_str(), a.count, samples.size(), match_s, matched.current_count,
      c.reliable ? (acknowledged ? ", all acknowledged" : ", NOT all acknowledged") : "",
      refused > 0 ? ", some writes refused" : "");
  if (refused > 0 || !acknowledged) {
    std::fprintf(stderr, "fuzzynav-ros2-raw write: %s: %u write(s) refused%s\n", c.topic.c_str(),
                 refused, acknowledged ? "" : "; the reader did not acknowledge every sample");
    return 1;
  }
  return 0;
}

struct ReadArgs {
  std::uint32_t count = 1;
  double timeout_s = 10.0;
  double until_idle_s = 0.0;  // > 0: after --count, on until this long without a sample
  std::string out;
};

int read_samples(const Common& c, const ReadArgs& a) {
  std::filesystem::create_directories(a.out);
  Participant p(c);
  dds::Subscriber* sub = p.get()->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (sub == nullptr) {
    throw std::runtime_error("cannot create a subscriber");
  }
  dds::DataReaderQos q = sub->get_default_datareader_qos();
  apply_qos(q, c);
  dds::DataReader* r = sub->create_datareader(p.topic(), q);
  if (r == nullptr) {
    throw std::runtime_error("cannot create a data reader on " + c.topic);
  }

  const auto t0 = Clock::now();
  auto last = t0;  // of the newest sample
  RawSample s;
  dds::SampleInfo info;
  std::uint32_t received = 0;
  auto done = [&] {
    return received >= a.count && (a.until_idle_s <= 0.0 || seconds_since(last) >= a.until_idle_s);
  };
  while (!done()) {
    const double left = a.timeout_s - seconds_since(t0);
    if (left <= 0.0) {
      if (received >= a.count) {
        break;  // enough, though still not idle: the timeout bounds the lingering too
      }
      dds::SubscriptionMatchedStatus matched;
      (void)r->get_subscription_matched_status(matched);
      std::fprintf(stderr,
                   "fuzzynav-ros2-raw read: %s: %u of %u sample(s) within %.1f s (%d writer(s) "
                   "matched)\n",
                   c.topic.c_str(), received, a.count, a.timeout_s, matched.current_count);
      return 1;
    }
    const double wait = std::min(left, 0.05);
    (void)r->wait_for_unread_message(
        eprosima::fastrtps::Duration_t(0, static_cast<std::uint32_t>(wait * 1e9)));
    while (r->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) {
        continue;  // an instance state change, no data
      }
      char name[32];
      std::snprintf(name, sizeof name, "%03u.cdr", received);
      std::ofstream f(std::filesystem::path(a.out) / name, std::ios::binary);
      f.write(reinterpret_cast<const char*>(s.bytes.data()),
              static_cast<std::streamsize>(s.bytes.size()));
      if (!f) {
        throw std::runtime_error(a.out + "/" + name + ": cannot write");
      }
      ++received;
      last = Clock::now();
      if (received >= a.count && a.until_idle_s <= 0.0) {
        break;  // exactly --count files
      }
    }
  }
  std::printf("fuzzynav-ros2-raw read: %s: %u sample(s) in %.2f s into %s\n", c.topic.c_str(),
              received, seconds_since(t0), a.out.c_str());
  return 0;
}

int run(int argc, char** argv) {
  CLI::App app{"Moves raw CDR payloads over Fast DDS under any topic and type name (test tool)"};
  app.require_subcommand(1);
  Common wc;
  WriteArgs wa;
  CLI::App* w =
      app.add_subcommand("write", "write a file's bytes as samples, once a reader matched");
  add_common(*w, wc);
  w->add_option("--file", wa.files,
                "payload file(s) (encapsulation header first); several: a "
                "burst of all of them each period")
      ->required()
      ->check(CLI::ExistingFile);
  w->add_option("--count", wa.count, "periods")->check(CLI::Range(1U, 1000000U));
  w->add_option("--period-ms", wa.period_ms, "period")->check(CLI::Range(0U, 60000U));
  w->add_option("--wait-match-s", wa.wait_match_s, "at most this long for a reader to match")
      ->check(CLI::Range(0.0, 600.0));
  w->add_option("--wait-ack-s", wa.wait_ack_s, "reliable: at most this long for acknowledgments")
      ->check(CLI::Range(0.0, 600.0));

  Common rc;
  ReadArgs ra;
  CLI::App* r = app.add_subcommand("read", "write each received sample's bytes to OUT/NNN.cdr");
  add_common(*r, rc);
  r->add_option("--count", ra.count, "samples to receive")
      ->required()
      ->check(CLI::Range(1U, 100000U));
  r->add_option("--timeout-s", ra.timeout_s, "at most this long")
      ->required()
      ->check(CLI::Range(0.0, 3600.0));
  r->add_option("--until-idle-s", ra.until_idle_s,
                "after --count samples, read on until this long passes without one (within "
                "--timeout-s)")
      ->check(CLI::Range(0.0, 600.0));
  r->add_option("--out", ra.out, "folder of the payload files")->required();
  CLI11_PARSE(app, argc, argv);

  if (w->parsed()) {
    return write_samples(wc, wa);
  }
  return read_samples(rc, ra);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzzynav-ros2-raw: %s\n", e.what());
    return 1;
  }
}
