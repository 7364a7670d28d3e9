#pragma once
// The value types of fuzzynav-viz's Foxglove WebSocket server (issue 21). C++17-clean on
// purpose: websocketpp 0.8.2 does not parse as C++20 (template-id constructors), so the
// translation unit that includes it (ws_core.cpp) is built as C++17 and shares these with the
// C++20 side (foxglove_server.hpp).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace fuzzynav::server::viz {

// One advertised channel (foxglove.websocket.v1 "advertise").
struct ChannelSpec {
  std::string topic;
  std::string encoding;         // "cdr" | "json"
  std::string schema_name;      // e.g. fuzzynav_msgs/msg/PlannerCycle, fuzzynav.Robots
  std::string schema;           // the schema text
  std::string schema_encoding;  // "ros2msg" | "jsonschema"
};

struct ServerOptions {
  std::string address = "127.0.0.1";
  std::uint16_t port = 8765;  // 0: ephemeral (FoxgloveServer::port() tells the bound one)
  // Non-empty: the WebSocket upgrade and GET / must carry ?token=TOKEN (a browser cannot set
  // a header on a WebSocket), else HTTP 401.
  std::string token;
  std::size_t max_clients = 64;      // WebSocket connections; more: HTTP 503
  std::size_t queue_messages = 256;  // per client; a full queue drops its oldest message
  // A client's queue is only moved into websocketpp while the connection holds less than this
  // (bytes written to it but not yet to the socket): a stalled reader costs at most this much.
  std::size_t max_buffered_bytes = 4 << 20;
  std::size_t max_incoming_bytes = 64 << 10;  // a bigger client frame closes it with 1009
  std::string name = "fuzzynav-viz";          // serverInfo.name
};

struct ClientStats {
  std::uint64_t id = 0;  // in connection order, from 1
  std::string remote;    // address:port
  std::string subprotocol;
  std::size_t subscriptions = 0;
  std::size_t queued = 0;  // messages waiting in its queue now
  std::uint64_t sent = 0;
  std::uint64_t dropped = 0;  // oldest messages dropped from its full queue
};

struct ServerStats {
  std::size_t clients_now = 0;
  std::uint64_t clients_total = 0;        // WebSocket connections opened since start
  std::uint64_t messages_sent = 0;        // Message Data frames handed to websocketpp
  std::uint64_t messages_dropped = 0;     // every client's, gone ones included
  std::uint64_t protocol_errors = 0;      // bad client input, oversized frames included
  std::uint64_t oversized_frames = 0;     // connections closed with 1009
  std::uint64_t refused_token = 0;        // HTTP 401 (WebSocket and GET /)
  std::uint64_t refused_full = 0;         // HTTP 503: max_clients reached
  std::uint64_t refused_subprotocol = 0;  // HTTP 400: neither foxglove subprotocol offered
  std::uint64_t http_requests = 0;        // plain HTTP requests answered
  std::vector<ClientStats> clients;       // the connected ones
};

}  // namespace fuzzynav::server::viz
