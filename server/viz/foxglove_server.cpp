#include "server/viz/foxglove_server.hpp"

#include <utility>

#include "server/viz/ws_core.hpp"

namespace fuzzynav::server::viz {

FoxgloveServer::FoxgloveServer(ServerOptions options)
    : core_(std::make_unique<detail::Core>(std::move(options))) {}

FoxgloveServer::~FoxgloveServer() {
  stop();
}

std::uint16_t FoxgloveServer::port() const noexcept {
  return core_->port();
}

std::uint32_t FoxgloveServer::add_channel(ChannelSpec channel) {
  return core_->add_channel(std::move(channel));
}

void FoxgloveServer::remove_channel(std::uint32_t id) {
  core_->remove_channel(id);
}

bool FoxgloveServer::has_subscribers(std::uint32_t id) const {
  return core_->has_subscribers(id);
}

void FoxgloveServer::publish(std::uint32_t channel, std::uint64_t log_time_ns,
                             std::span<const std::uint8_t> payload) {
  core_->publish(channel, log_time_ns, payload.data(), payload.size());
}

ServerStats FoxgloveServer::stats() const {
  return core_->stats();
}

void FoxgloveServer::stop() {
  core_->stop();
}

}  // namespace fuzzynav::server::viz
