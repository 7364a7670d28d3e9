#pragma once
// fuzzynav-viz (issue 21): a Foxglove WebSocket protocol server (foxglove.websocket.v1,
// written from the public spec, foxglove/ws-protocol docs/spec.md) and, on the same port, the
// built-in page (server/viz/page/, embedded at build time).
//   - On connect: serverInfo (no optional capabilities), then advertise with every channel.
//     The subprotocols foxglove.websocket.v1 and foxglove.sdk.v1 are accepted (the one the
//     client offers first); a client offering neither is refused with HTTP 400.
//   - Clients subscribe/unsubscribe; each subscription receives binary Message Data frames
//     (0x01, uint32 subscription id, uint64 log time ns, payload; little-endian).
//   - Bad client input (malformed JSON, unknown op, bad fields, unknown channel or
//     subscription, binary frames: no clientPublish) is answered with a status error and
//     counted; the connection stays open. A frame over max_incoming_bytes closes it (1009).
//   - publish() never waits on a client: it copies the payload once and queues it for each
//     subscriber (bounded, the oldest dropped and counted); the asio thread moves a queue into
//     the connection only while that holds less than max_buffered_bytes, so a stalled reader
//     loses old messages and slows no one else.
//   - Plain HTTP: GET / and its assets (no-store, a Content-Security-Policy of 'self' and ws:
//     to the same host), 404 for other paths, 405 for other methods.
// Every member function is thread-safe; the asio loop runs on the server's own thread
// ("fuzzynav-viz").
#include <cstdint>
#include <memory>
#include <span>

#include "server/viz/viz_types.hpp"

namespace fuzzynav::server::viz {

namespace detail {
class Core;
}

class FoxgloveServer {
 public:
  // Binds and starts the asio thread. Throws std::runtime_error ("ADDR:PORT: what") when the
  // address is invalid or cannot be bound.
  explicit FoxgloveServer(ServerOptions options);
  ~FoxgloveServer();  // stop()
  FoxgloveServer(const FoxgloveServer&) = delete;
  FoxgloveServer& operator=(const FoxgloveServer&) = delete;

  // The bound port (the ephemeral one when options.port was 0).
  [[nodiscard]] std::uint16_t port() const noexcept;

  // Advertised to every connected client now and to later ones on connect. Ids from 1, never
  // reused.
  std::uint32_t add_channel(ChannelSpec channel);
  // Unadvertised; its subscriptions end and their queued messages are discarded.
  void remove_channel(std::uint32_t id);
  // Whether any client subscribes to `id` (lets the feeder skip encoding).
  [[nodiscard]] bool has_subscribers(std::uint32_t id) const;
  // Queues one message for each subscription of `channel`; returns without waiting on any
  // client. Ignored after stop() and for channels without subscribers.
  void publish(std::uint32_t channel, std::uint64_t log_time_ns,
               std::span<const std::uint8_t> payload);

  [[nodiscard]] ServerStats stats() const;
  // Closes every connection (going away), stops listening and joins. Idempotent.
  void stop();

 private:
  std::unique_ptr<detail::Core> core_;
};

}  // namespace fuzzynav::server::viz
