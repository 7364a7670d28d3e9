#include <dds/dds.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <thread>

#include "fuzzynav_msgs.h"
#include "server/cyclonedds/cyclone_config.hpp"
#include "tests/bench/latency/pong.hpp"

namespace fuzzynav::bench {

namespace cyclone = server::cyclonedds;
using server::transport::Topic;

namespace {

dds_duration_t to_duration(double seconds) {
  return std::isinf(seconds) ? DDS_INFINITY
                             : static_cast<dds_duration_t>(std::llround(seconds * 1e9));
}

// The endpoint QoS of config/qos/cyclonedds.xml, applied as the Cyclone backend applies it.
dds_qos_t* make_qos(const cyclone::EndpointQos& q, bool writer) {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos,
                       q.reliability == cyclone::Reliability::kReliable
                           ? DDS_RELIABILITY_RELIABLE
                           : DDS_RELIABILITY_BEST_EFFORT,
                       to_duration(writer ? q.max_blocking_s : 0.1));
  dds_qset_durability(qos, q.durability == cyclone::Durability::kTransientLocal
                               ? DDS_DURABILITY_TRANSIENT_LOCAL
                               : DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, q.history_depth);
  dds_qset_deadline(qos, to_duration(q.deadline_s));
  dds_liveliness_kind_t kind = DDS_LIVELINESS_AUTOMATIC;
  if (q.liveliness == cyclone::Liveliness::kManualByParticipant) {
    kind = DDS_LIVELINESS_MANUAL_BY_PARTICIPANT;
  } else if (q.liveliness == cyclone::Liveliness::kManualByTopic) {
    kind = DDS_LIVELINESS_MANUAL_BY_TOPIC;
  }
  dds_qset_liveliness(qos, kind, to_duration(q.lease_s));
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(qos, 1, &xcdr1);
  return qos;
}

struct Echo {
  dds_entity_t writer = 0;
  fuzzynav_msg_SonarScan scan{};
  fuzzynav_msg_SteeringCommand command{};
  std::uint64_t seq = 0;
  std::atomic<std::uint64_t> echoes{0};
};

void on_scan(dds_entity_t reader, void* arg) {
  auto* e = static_cast<Echo*>(arg);
  void* buffers[1] = {&e->scan};
  dds_sample_info_t info;
  for (int i = 0; i < 1024 && dds_take(reader, buffers, &info, 1, 1) > 0; ++i) {
    if (!info.valid_data) {
      continue;
    }
    std::memcpy(e->command.robot_id, e->scan.robot_id, sizeof e->command.robot_id);
    e->command.seq = ++e->seq;
    e->command.sonar_seq = e->scan.seq;
    e->command.sonar_stamp_ns = e->scan.stamp_ns;
    e->command.stamp_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                              std::chrono::steady_clock::now().time_since_epoch())
                              .count();
    e->command.robot_state = 1;  // active
    if (dds_write(e->writer, &e->command) == DDS_RETCODE_OK) {
      e->echoes.fetch_add(1, std::memory_order_relaxed);
    }
  }
}

}  // namespace

std::uint64_t run_cyclonedds_pong(const PongOptions& options, const std::atomic<bool>& stop) {
  const cyclone::CycloneConfig config = cyclone::load_cyclone_config(options.qos_file);
  const dds_entity_t domain =
      dds_create_domain(static_cast<dds_domainid_t>(options.domain_id), config.domain_xml.c_str());
  if (domain < 0) {
    throw std::runtime_error(options.qos_file + ": Cyclone DDS rejected the configuration");
  }
  const dds_entity_t participant =
      dds_create_participant(static_cast<dds_domainid_t>(options.domain_id), nullptr, nullptr);
  if (participant < 0) {
    dds_delete(domain);
    throw std::runtime_error("pong: cannot create a Cyclone DDS participant");
  }
  Echo echo;
  const std::string scan_name = options.topic_prefix + "/sonar";
  const std::string command_name = options.topic_prefix + "/cmd";
  const dds_entity_t scan_topic = dds_create_topic(participant, &fuzzynav_msg_SonarScan_desc,
                                                   scan_name.c_str(), nullptr, nullptr);
  const dds_entity_t command_topic = dds_create_topic(
      participant, &fuzzynav_msg_SteeringCommand_desc, command_name.c_str(), nullptr, nullptr);
  dds_qos_t* wqos = make_qos(config.writer(Topic::kCommand), true);
  echo.writer = dds_create_writer(participant, command_topic, wqos, nullptr);
  dds_delete_qos(wqos);
  dds_listener_t* listener = dds_create_listener(&echo);
  dds_lset_data_available(listener, &on_scan);
  dds_qos_t* rqos = make_qos(config.reader(Topic::kSonar), false);
  const dds_entity_t reader = dds_create_reader(participant, scan_topic, rqos, listener);
  dds_delete_qos(rqos);
  dds_delete_listener(listener);
  if (scan_topic < 0 || command_topic < 0 || echo.writer < 0 || reader < 0) {
    dds_delete(participant);
    dds_delete(domain);
    throw std::runtime_error("pong: cannot create the Cyclone DDS endpoints");
  }
  while (!stop.load()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const std::uint64_t echoes = echo.echoes.load();
  dds_delete(reader);  // no callback runs after this returns
  dds_delete(participant);
  dds_delete(domain);
  dds_sample_free(&echo.scan, &fuzzynav_msg_SonarScan_desc, DDS_FREE_CONTENTS);
  return echoes;
}

}  // namespace fuzzynav::bench
