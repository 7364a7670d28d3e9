#include "tests/integration/raw_sonar_writer_cyclonedds.hpp"

#include <dds/dds.h>
#include <dds/ddsi/ddsi_cdrstream.h>  // dds_stream_countops: the length of an ops array

#include <chrono>
#include <cmath>
#include <cstddef>
#include <memory>
#include <stdexcept>
#include <vector>

#include "fuzzynav_msgs.h"  // idlc's (build/<preset>/idl/cyclonedds/)
#include "server/cyclonedds/cyclone_config.hpp"

namespace fuzzynav::testing {

namespace cyc = server::cyclonedds;

namespace {

std::runtime_error failure(const std::string& what, dds_return_t rc) {
  return std::runtime_error("raw Cyclone writer: " + what + " (" +
                            dds_strretcode(rc < 0 ? rc : -rc) + ")");
}

dds_duration_t to_duration(double seconds) {
  return std::isinf(seconds) ? DDS_INFINITY
                             : static_cast<dds_duration_t>(std::llround(seconds * 1e9));
}

// The ops of the idlc-generated SonarScan with the bound of `readings` raised to `bound`.
// Why a copied descriptor rather than a second IDL: it is the generated type itself, op for op,
// so the only difference a reader can see is the sequence length on the wire. The bound is
// found as the one op "ADR | BSQ" at offsetof(readings) whose bound word is the IDL's; a
// change of idlc's layout (no such op, or two) fails here loudly instead of silently sending
// something else.
std::vector<std::uint32_t> ops_with_bound(const dds_topic_descriptor_t& real, std::uint32_t bound) {
  const std::uint32_t n = dds_stream_countops(real.m_ops, real.m_nkeys, real.m_keys);
  std::vector<std::uint32_t> ops(real.m_ops, real.m_ops + n);
  std::size_t found = 0;
  for (std::size_t i = 0; i + 2 < ops.size(); ++i) {
    if (DDS_OP(ops[i]) == DDS_OP_ADR && DDS_OP_TYPE(ops[i]) == DDS_OP_VAL_BSQ &&
        ops[i + 1] == offsetof(fuzzynav_msg_SonarScan, readings) &&
        ops[i + 2] == fuzzynav_msg_kMaxReadings) {
      ops[i + 2] = bound;
      ++found;
    }
  }
  if (found != 1) {
    throw std::runtime_error("raw Cyclone writer: expected one bounded sequence op of " +
                             std::to_string(fuzzynav_msg_kMaxReadings) +
                             " readings in fuzzynav_msg_SonarScan_desc, found " +
                             std::to_string(found) + " (idlc's layout changed?)");
  }
  return ops;
}

}  // namespace

struct RawCycloneSonarWriter::Impl {
  std::vector<std::uint32_t> ops;
  std::unique_ptr<dds_topic_descriptor_t> descriptor;
  dds_entity_t domain = 0;
  dds_entity_t participant = 0;
  dds_entity_t writer = 0;
  std::uint64_t seq = 0;
  std::vector<fuzzynav_msg_RangeReading> readings;

  ~Impl() {
    if (participant > 0) {
      (void)dds_delete(participant);
    }
    if (domain > 0) {
      (void)dds_delete(domain);
    }
  }
};

RawCycloneSonarWriter::RawCycloneSonarWriter(int domain, const std::string& cyclone_config,
                                             std::uint32_t wire_bound)
    : impl_(new Impl) {
  std::unique_ptr<Impl> guard(impl_);
  const dds_topic_descriptor_t& real = fuzzynav_msg_SonarScan_desc;
  impl_->ops = ops_with_bound(real, wire_bound);
  // Same type name, keys, flags and type information as the real type. The type information
  // (XTypes type identifiers, which Cyclone 0.10 sends in discovery) still describes the
  // 256-reading IDL: kept, so that in discovery this writer is a real Cyclone robot and only
  // the payload differs. Both daemons match it so (the test sees it planned on at the bound);
  // clearing it was not needed, so not tried.
  impl_->descriptor.reset(new dds_topic_descriptor_t{
      real.m_size, real.m_align, real.m_flagset, real.m_nkeys, real.m_typename, real.m_keys,
      real.m_nops, impl_->ops.data(), real.m_meta, real.type_information, real.type_mapping,
      real.restrict_data_representation});

  // The network settings of config/qos/cyclonedds.xml (loopback, unicast peers), as the
  // project's Cyclone transport hands them to dds_create_domain.
  const cyc::CycloneConfig config = cyc::load_cyclone_config(cyclone_config);
  impl_->domain = dds_create_domain(static_cast<dds_domainid_t>(domain), config.domain_xml.c_str());
  if (impl_->domain < 0) {
    throw failure("no domain", impl_->domain);
  }
  impl_->participant =
      dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
  if (impl_->participant < 0) {
    throw failure("no participant", impl_->participant);
  }
  const dds_entity_t topic = dds_create_topic(impl_->participant, impl_->descriptor.get(),
                                              "fuzzynav/sonar", nullptr, nullptr);
  if (topic < 0) {
    throw failure("no topic", topic);
  }
  // The sonar writer QoS of the same file: what every robot offers, which the daemon's sonar
  // reader (best effort, deadline 0.5 s, automatic liveliness 3 s) accepts.
  const cyc::EndpointQos& q = config.writer(server::transport::Topic::kSonar);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos,
                       q.reliability == cyc::Reliability::kReliable ? DDS_RELIABILITY_RELIABLE
                                                                    : DDS_RELIABILITY_BEST_EFFORT,
                       to_duration(q.max_blocking_s));
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, q.history_depth);
  dds_qset_deadline(qos, to_duration(q.deadline_s));
  dds_qset_liveliness(qos, DDS_LIVELINESS_AUTOMATIC, to_duration(q.lease_s));
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(qos, 1, &xcdr1);
  impl_->writer = dds_create_writer(impl_->participant, topic, qos, nullptr);
  dds_delete_qos(qos);
  if (impl_->writer < 0) {
    throw failure("no data writer", impl_->writer);
  }
  (void)guard.release();
}

RawCycloneSonarWriter::~RawCycloneSonarWriter() {
  delete impl_;
}

std::uint64_t RawCycloneSonarWriter::last_seq() const {
  return impl_->seq;
}

std::uint32_t RawCycloneSonarWriter::matched() const {
  dds_publication_matched_status_t status{};
  if (dds_get_publication_matched_status(impl_->writer, &status) != DDS_RETCODE_OK) {
    return 0;
  }
  return status.current_count;
}

bool RawCycloneSonarWriter::write_ring(const std::string& robot_id, std::size_t count) {
  impl_->readings.assign(count, fuzzynav_msg_RangeReading{});
  for (std::size_t i = 0; i < count; ++i) {
    fuzzynav_msg_RangeReading& r = impl_->readings[i];
    r.bearing_rad = -M_PI + 2.0 * M_PI * static_cast<double>(i) / static_cast<double>(count);
    r.range_m = 3.0;
    r.min_range_m = 0.1;
    r.max_range_m = 5.0;
    r.valid = true;
  }
  fuzzynav_msg_SonarScan scan{};
  robot_id.copy(scan.robot_id, sizeof(scan.robot_id) - 1);
  scan.seq = ++impl_->seq;
  // The sender's clock, CLOCK_MONOTONIC as the test's other robots stamp (latency only).
  scan.stamp_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                      std::chrono::steady_clock::now().time_since_epoch())
                      .count();
  scan.readings._buffer = impl_->readings.data();
  scan.readings._length = static_cast<std::uint32_t>(count);
  scan.readings._maximum = static_cast<std::uint32_t>(count);
  scan.readings._release = false;
  return dds_write(impl_->writer, &scan) == DDS_RETCODE_OK;
}

}  // namespace fuzzynav::testing
