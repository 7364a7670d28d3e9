// The Foxglove WebSocket server on websocketpp (C++17: see ws_core.hpp). One asio thread owns
// every connection; the feeder's threads only touch the shared state under `mutex` (channels,
// clients' subscriptions and queues, counters) and post work to the asio thread.
#include "server/viz/ws_core.hpp"

#include <pthread.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <deque>
#include <limits>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <stdexcept>
#include <string_view>
#include <thread>
#include <utility>
#include <vector>
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include "server/viz/page_assets.hpp"

namespace fuzzynav::server::viz::detail {
namespace {

using WsServer = websocketpp::server<websocketpp::config::asio>;
using ConnectionPtr = WsServer::connection_ptr;
using Hdl = websocketpp::connection_hdl;
using Json = nlohmann::json;
namespace http_status = websocketpp::http::status_code;

// In the order of preference when a client offers both.
constexpr std::array<std::string_view, 2> kSubprotocols = {"foxglove.websocket.v1",
                                                           "foxglove.sdk.v1"};
constexpr std::uint8_t kOpMessageData = 0x01;
constexpr int kStatusError = 2;
constexpr std::size_t kHeaderBytes = 1 + 4 + 8;
// A flush hands at most this many messages to one connection before yielding to the others.
constexpr std::size_t kFlushBatch = 64;
// How often a connection whose buffer is full is looked at again (websocketpp has no
// "written" callback).
constexpr auto kRetryPeriod = std::chrono::milliseconds(10);
// How long stop() waits for the close handshakes (a stalled client never answers).
constexpr auto kStopGrace = std::chrono::milliseconds(1000);

struct Queued {
  std::uint32_t subscription = 0;
  std::uint64_t log_time_ns = 0;
  std::shared_ptr<const std::vector<std::uint8_t>> payload;  // shared by every subscriber
};

struct Client {
  Hdl hdl;
  ClientStats stats;
  std::map<std::uint32_t, std::uint32_t> subscriptions;  // subscription id -> channel
  std::map<std::uint32_t, std::uint32_t> by_channel;     // channel -> subscription id
  std::deque<Queued> queue;
  bool flush_scheduled = false;  // a flush is posted or its retry timer armed
  bool closed = false;
  std::unique_ptr<asio::steady_timer> retry;  // asio thread only
};

std::string endpoint_text(const std::string& address, std::uint16_t port) {
  return (address.find(':') != std::string::npos ? "[" + address + "]" : address) + ":" +
         std::to_string(port);
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') {
    return c - '0';
  }
  if (c >= 'a' && c <= 'f') {
    return c - 'a' + 10;
  }
  if (c >= 'A' && c <= 'F') {
    return c - 'A' + 10;
  }
  return -1;
}

// The value of `key` in a URL query ("a=1&token=x"), %XX decoded; nullopt when absent.
std::optional<std::string> query_value(std::string_view query, std::string_view key) {
  while (!query.empty()) {
    const std::size_t amp = query.find('&');
    const std::string_view pair = query.substr(0, amp);
    query = amp == std::string_view::npos ? std::string_view{} : query.substr(amp + 1);
    const std::size_t eq = pair.find('=');
    if (pair.substr(0, eq) != key) {
      continue;
    }
    std::string out;
    const std::string_view raw = eq == std::string_view::npos ? "" : pair.substr(eq + 1);
    for (std::size_t i = 0; i < raw.size(); ++i) {
      const int hi = raw[i] == '%' && i + 2 < raw.size() ? hex_digit(raw[i + 1]) : -1;
      const int lo = hi >= 0 ? hex_digit(raw[i + 2]) : -1;
      if (lo >= 0) {
        out.push_back(static_cast<char>(hi * 16 + lo));
        i += 2;
      } else {
        out.push_back(raw[i]);
      }
    }
    return out;
  }
  return std::nullopt;
}

// Constant time in the length of `expected`: a wrong token's prefix is not timed out of us.
bool same_token(const std::string& given, const std::string& expected) {
  unsigned diff = given.size() == expected.size() ? 0U : 1U;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const char g = i < given.size() ? given[i] : '\0';
    diff |= static_cast<unsigned>(static_cast<unsigned char>(g) ^
                                  static_cast<unsigned char>(expected[i]));
  }
  return diff == 0;
}

std::optional<std::uint32_t> as_u32(const Json& v) {
  if (v.is_number_unsigned()) {
    const auto x = v.get<std::uint64_t>();
    if (x <= std::numeric_limits<std::uint32_t>::max()) {
      return static_cast<std::uint32_t>(x);
    }
  } else if (v.is_number_integer()) {
    const auto x = v.get<std::int64_t>();
    if (x >= 0 && x <= std::numeric_limits<std::uint32_t>::max()) {
      return static_cast<std::uint32_t>(x);
    }
  }
  return std::nullopt;
}

Json channel_json(std::uint32_t id, const ChannelSpec& c) {
  return Json{{"id", id},
              {"topic", c.topic},
              {"encoding", c.encoding},
              {"schemaName", c.schema_name},
              {"schema", c.schema},
              {"schemaEncoding", c.schema_encoding}};
}

std::string status_json(const std::string& message) {
  return Json{{"op", "status"}, {"level", kStatusError}, {"message", message}}.dump();
}

// Host header as it may appear in the CSP (host, host:port, [v6]:port); empty otherwise.
std::string csp_host(const std::string& host) {
  if (host.empty() || host.size() > 255) {
    return {};
  }
  for (const char c : host) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '-' || c == ':' || c == '[' || c == ']';
    if (!ok) {
      return {};
    }
  }
  return host;
}

}  // namespace

struct Core::Impl {
  explicit Impl(ServerOptions o) : options(std::move(o)) {}

  void start();
  void run() noexcept;
  void stop();
  void begin_shutdown();

  bool on_validate(const Hdl& hdl);
  void on_open(const Hdl& hdl);
  void on_close(const Hdl& hdl);
  void on_fail(const Hdl& hdl);
  void on_http(const Hdl& hdl);
  void on_message(const Hdl& hdl, const WsServer::message_ptr& msg);
  void handle_text(Client& client, const ConnectionPtr& con, const std::string& text);
  void subscribe(Client& client, const Json& request, std::vector<std::string>& errors);
  void unsubscribe(Client& client, const Json& request, std::vector<std::string>& errors);
  void send_status(const ConnectionPtr& con, const std::string& message);
  void flush(const std::shared_ptr<Client>& client);
  void schedule_flush(const std::shared_ptr<Client>& client);
  bool token_ok(std::string_view query) const;
  void refuse(const ConnectionPtr& con, http_status::value code,
              std::uint64_t ServerStats::*counter, const char* why);
  // Under `mutex`: ends one subscription and discards its queued messages.
  void drop_subscription(Client& client, std::uint32_t subscription, std::uint32_t channel);

  const ServerOptions options;
  std::string session_id;
  std::uint16_t port = 0;
  WsServer ws;  // before everything that holds its io_context's objects

  mutable std::mutex mutex;
  std::map<std::uint32_t, ChannelSpec> channels;
  std::map<std::uint32_t, std::size_t> subscribers;                      // channel -> subscriptions
  std::map<Hdl, std::shared_ptr<Client>, std::owner_less<Hdl>> clients;  // open connections
  std::set<Hdl, std::owner_less<Hdl>> admitted;                          // validated, not yet open
  ServerStats totals;  // the counters; clients_now and clients filled by stats()
  std::uint64_t next_client_id = 1;
  std::uint32_t next_channel_id = 1;
  bool stopping = false;

  std::mutex stop_mutex;
  bool stopped = false;
  std::unique_ptr<asio::steady_timer> stop_timer;  // asio thread only
  std::thread thread;
};

void Core::Impl::start() {
  session_id = std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(
                                  std::chrono::system_clock::now().time_since_epoch())
                                  .count());
  const std::string where = endpoint_text(options.address, options.port);
  std::error_code ec;
  asio::ip::address address = asio::ip::make_address(options.address, ec);
  if (ec) {
    throw std::runtime_error(where + ": invalid address: " + ec.message());
  }
  // websocketpp's own logging goes nowhere: refusals and errors are logged here, sparingly.
  ws.clear_access_channels(websocketpp::log::alevel::all);
  ws.clear_error_channels(websocketpp::log::elevel::all);
  ws.init_asio(ec);
  if (ec) {
    throw std::runtime_error(where + ": " + ec.message());
  }
  ws.set_reuse_addr(true);
  ws.set_max_message_size(options.max_incoming_bytes);
  ws.set_max_http_body_size(options.max_incoming_bytes);
  ws.set_validate_handler([this](Hdl h) { return on_validate(h); });
  ws.set_open_handler([this](Hdl h) { on_open(h); });
  ws.set_close_handler([this](Hdl h) { on_close(h); });
  ws.set_fail_handler([this](Hdl h) { on_fail(h); });
  ws.set_http_handler([this](Hdl h) { on_http(h); });
  ws.set_message_handler([this](Hdl h, WsServer::message_ptr m) { on_message(h, m); });
  ws.listen(asio::ip::tcp::endpoint(address, options.port), ec);
  if (ec) {
    throw std::runtime_error(where + ": " + ec.message());
  }
  ws.start_accept(ec);
  if (ec) {
    throw std::runtime_error(where + ": " + ec.message());
  }
  const auto local = ws.get_local_endpoint(ec);
  if (ec) {
    throw std::runtime_error(where + ": " + ec.message());
  }
  port = local.port();
  thread = std::thread([this] { run(); });
}

void Core::Impl::run() noexcept {
  pthread_setname_np(pthread_self(), "fuzzynav-viz");
  for (;;) {
    try {
      ws.run();
      return;
    } catch (const std::exception& e) {
      // A handler's exception ends run(); the loop goes on serving the other connections.
      spdlog::error("viz: {}", e.what());
    }
  }
}

void Core::Impl::stop() {
  const std::lock_guard<std::mutex> once(stop_mutex);
  if (stopped) {
    return;
  }
  {
    const std::lock_guard<std::mutex> lock(mutex);
    stopping = true;
  }
  asio::post(ws.get_io_service(), [this] { begin_shutdown(); });
  if (thread.joinable()) {
    thread.join();
  }
  stopped = true;
}

void Core::Impl::begin_shutdown() {
  std::error_code ec;
  ws.stop_listening(ec);
  std::vector<Hdl> open;
  {
    const std::lock_guard<std::mutex> lock(mutex);
    for (const auto& [hdl, client] : clients) {
      open.push_back(hdl);
    }
  }
  for (const Hdl& hdl : open) {
    ws.close(hdl, websocketpp::close::status::going_away, "server stopping", ec);
  }
  if (open.empty()) {
    ws.stop();
    return;
  }
  // The close handshakes end in on_close (the last one stops the loop); a client that never
  // reads does not hold the stop up longer than this.
  stop_timer = std::make_unique<asio::steady_timer>(ws.get_io_service(), kStopGrace);
  stop_timer->async_wait([this](const std::error_code&) { ws.stop(); });
}

bool Core::Impl::token_ok(std::string_view query) const {
  if (options.token.empty()) {
    return true;
  }
  const auto given = query_value(query, "token");
  return given.has_value() && same_token(*given, options.token);
}

void Core::Impl::refuse(const ConnectionPtr& con, http_status::value code,
                        std::uint64_t ServerStats::*counter, const char* why) {
  {
    const std::lock_guard<std::mutex> lock(mutex);
    ++(totals.*counter);
  }
  con->set_status(code);
  con->replace_header("Content-Type", "text/plain; charset=utf-8");
  con->replace_header("Cache-Control", "no-store");
  con->set_body(std::string(why) + "\n");
  spdlog::warn("viz: refused {}: {}", con->get_remote_endpoint(), why);
}

bool Core::Impl::on_validate(const Hdl& hdl) {
  std::error_code ec;
  const ConnectionPtr con = ws.get_con_from_hdl(hdl, ec);
  if (ec) {
    return false;
  }
  const std::string& resource = con->get_resource();
  const std::size_t q = resource.find('?');
  if (!token_ok(q == std::string::npos ? std::string_view{}
                                       : std::string_view(resource).substr(q + 1))) {
    refuse(con, http_status::unauthorized, &ServerStats::refused_token, "missing or wrong token");
    return false;
  }
  std::string chosen;
  for (const std::string& offered : con->get_requested_subprotocols()) {
    for (const std::string_view p : kSubprotocols) {
      if (chosen.empty() && offered == p) {
        chosen = offered;
      }
    }
  }
  if (chosen.empty()) {
    refuse(con, http_status::bad_request, &ServerStats::refused_subprotocol,
           "the WebSocket subprotocol foxglove.websocket.v1 is required");
    return false;
  }
  {
    const std::lock_guard<std::mutex> lock(mutex);
    if (stopping || clients.size() + admitted.size() >= options.max_clients) {
      ++totals.refused_full;
      con->set_status(http_status::service_unavailable);
      con->set_body("too many clients\n");
      spdlog::warn("viz: refused {}: {} clients connected", con->get_remote_endpoint(),
                   clients.size() + admitted.size());
      return false;
    }
    admitted.insert(hdl);
  }
  con->select_subprotocol(chosen, ec);
  return !ec;
}

void Core::Impl::on_open(const Hdl& hdl) {
  std::error_code ec;
  const ConnectionPtr con = ws.get_con_from_hdl(hdl, ec);
  if (ec) {
    return;
  }
  std::string info;
  std::string advertise;
  {
    const std::lock_guard<std::mutex> lock(mutex);
    admitted.erase(hdl);
    auto client = std::make_shared<Client>();
    client->hdl = hdl;
    client->stats.id = next_client_id++;
    client->stats.remote = con->get_remote_endpoint();
    client->stats.subprotocol = con->get_subprotocol();
    clients.emplace(hdl, std::move(client));
    ++totals.clients_total;
    info = Json{{"op", "serverInfo"},
                {"name", options.name},
                // Only what is implemented: none of the optional capabilities (no
                // clientPublish, hence no supportedEncodings, which the spec ties to it).
                {"capabilities", Json::array()},
                {"metadata", Json::object()},
                {"sessionId", session_id}}
               .dump();
    Json list = Json::array();
    for (const auto& [id, spec] : channels) {
      list.push_back(channel_json(id, spec));
    }
    advertise = Json{{"op", "advertise"}, {"channels", std::move(list)}}.dump();
  }
  ec = con->send(info, websocketpp::frame::opcode::text);
  ec = con->send(advertise, websocketpp::frame::opcode::text);
}

void Core::Impl::on_close(const Hdl& hdl) {
  std::error_code ec;
  const ConnectionPtr con = ws.get_con_from_hdl(hdl, ec);
  bool last = false;
  {
    const std::lock_guard<std::mutex> lock(mutex);
    if (auto it = clients.find(hdl); it != clients.end()) {
      Client& client = *it->second;
      for (const auto& [channel, subscription] : client.by_channel) {
        if (auto s = subscribers.find(channel); s != subscribers.end() && --s->second == 0) {
          subscribers.erase(s);
        }
      }
      client.closed = true;
      client.queue.clear();
      client.retry.reset();
      clients.erase(it);
    }
    admitted.erase(hdl);
    if (!ec && con->get_local_close_code() == websocketpp::close::status::message_too_big) {
      ++totals.oversized_frames;
      ++totals.protocol_errors;
    }
    last = stopping && clients.empty();
  }
  if (last) {
    ws.stop();
  }
}

void Core::Impl::on_fail(const Hdl& hdl) {
  const std::lock_guard<std::mutex> lock(mutex);
  admitted.erase(hdl);
}

void Core::Impl::on_http(const Hdl& hdl) {
  std::error_code ec;
  const ConnectionPtr con = ws.get_con_from_hdl(hdl, ec);
  if (ec) {
    return;
  }
  {
    const std::lock_guard<std::mutex> lock(mutex);
    ++totals.http_requests;
  }
  const std::string& resource = con->get_resource();
  const std::size_t q = resource.find('?');
  std::string path = resource.substr(0, q);
  const std::string_view query =
      q == std::string::npos ? std::string_view{} : std::string_view(resource).substr(q + 1);
  con->replace_header("Cache-Control", "no-store");
  con->replace_header("X-Content-Type-Options", "nosniff");
  con->replace_header("Referrer-Policy", "no-referrer");
  if (con->get_request().get_method() != "GET") {
    con->set_status(http_status::method_not_allowed);
    con->replace_header("Allow", "GET");
    con->replace_header("Content-Type", "text/plain; charset=utf-8");
    con->set_body("method not allowed\n");
    return;
  }
  if (path == "/") {
    path = "/index.html";
  }
  const PageAsset* asset = find_page_asset(path);
  if (asset == nullptr) {
    con->set_status(http_status::not_found);
    con->replace_header("Content-Type", "text/plain; charset=utf-8");
    con->set_body("not found\n");
    return;
  }
  // The page is what carries the token on to its WebSocket; its scripts and styles hold no
  // secret and are loaded without it.
  if (path == "/index.html" && !token_ok(query)) {
    refuse(con, http_status::unauthorized, &ServerStats::refused_token, "missing or wrong token");
    return;
  }
  std::string csp = "default-src 'self'; connect-src 'self'";
  if (const std::string host = csp_host(con->get_request().get_header("Host")); !host.empty()) {
    csp += " ws://" + host;
  }
  csp += "; img-src 'self' data:; base-uri 'none'; form-action 'none'; frame-ancestors 'none'";
  con->replace_header("Content-Security-Policy", csp);
  con->replace_header("Content-Type", std::string(asset->content_type));
  con->set_body(std::string(reinterpret_cast<const char*>(asset->data), asset->size));
  con->set_status(http_status::ok);
}

void Core::Impl::on_message(const Hdl& hdl, const WsServer::message_ptr& msg) {
  std::error_code ec;
  const ConnectionPtr con = ws.get_con_from_hdl(hdl, ec);
  if (ec) {
    return;
  }
  std::shared_ptr<Client> client;
  {
    const std::lock_guard<std::mutex> lock(mutex);
    if (auto it = clients.find(hdl); it != clients.end()) {
      client = it->second;
    }
  }
  if (!client) {
    return;
  }
  if (msg->get_opcode() != websocketpp::frame::opcode::text) {
    send_status(con, "binary messages are not accepted: this server does not offer clientPublish");
    return;
  }
  handle_text(*client, con, msg->get_payload());
}

void Core::Impl::handle_text(Client& client, const ConnectionPtr& con, const std::string& text) {
  const Json request = Json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (request.is_discarded()) {
    send_status(con, "malformed JSON");
    return;
  }
  if (!request.is_object()) {
    send_status(con, "a message must be a JSON object");
    return;
  }
  const auto op = request.find("op");
  if (op == request.end() || !op->is_string()) {
    send_status(con, "a message must have a string field \"op\"");
    return;
  }
  const auto& name = op->get_ref<const std::string&>();
  std::vector<std::string> errors;
  if (name == "subscribe") {
    subscribe(client, request, errors);
  } else if (name == "unsubscribe") {
    unsubscribe(client, request, errors);
  } else {
    // Covers the ops of capabilities not offered (advertise, getParameters, ...).
    errors.push_back("unsupported op \"" + name.substr(0, 64) + "\"");
  }
  for (const std::string& e : errors) {
    send_status(con, e);
  }
}

void Core::Impl::subscribe(Client& client, const Json& request, std::vector<std::string>& errors) {
  const auto list = request.find("subscriptions");
  if (list == request.end() || !list->is_array()) {
    errors.emplace_back("subscribe: \"subscriptions\" must be an array");
    return;
  }
  const std::lock_guard<std::mutex> lock(mutex);
  for (const Json& s : *list) {
    if (!s.is_object() || !s.contains("id") || !s.contains("channelId")) {
      errors.emplace_back("subscribe: each subscription must be an object with id and channelId");
      continue;
    }
    const auto id = as_u32(s["id"]);
    const auto channel = as_u32(s["channelId"]);
    if (!id || !channel) {
      errors.emplace_back("subscribe: id and channelId must be unsigned 32-bit integers");
      continue;
    }
    if (channels.count(*channel) == 0) {
      errors.push_back("subscribe: channel " + std::to_string(*channel) + " is not advertised");
      continue;
    }
    if (client.subscriptions.count(*id) != 0) {
      errors.push_back("subscribe: subscription id " + std::to_string(*id) + " is already in use");
      continue;
    }
    if (auto have = client.by_channel.find(*channel); have != client.by_channel.end()) {
      // The spec: one subscription per channel and client.
      errors.push_back("subscribe: channel " + std::to_string(*channel) +
                       " is already subscribed (subscription " + std::to_string(have->second) +
                       ")");
      continue;
    }
    client.subscriptions.emplace(*id, *channel);
    client.by_channel.emplace(*channel, *id);
    ++subscribers[*channel];
  }
}

void Core::Impl::unsubscribe(Client& client, const Json& request,
                             std::vector<std::string>& errors) {
  const auto list = request.find("subscriptionIds");
  if (list == request.end() || !list->is_array()) {
    errors.emplace_back("unsubscribe: \"subscriptionIds\" must be an array");
    return;
  }
  const std::lock_guard<std::mutex> lock(mutex);
  for (const Json& v : *list) {
    const auto id = as_u32(v);
    if (!id) {
      errors.emplace_back("unsubscribe: subscription ids must be unsigned 32-bit integers");
      continue;
    }
    const auto it = client.subscriptions.find(*id);
    if (it == client.subscriptions.end()) {
      errors.push_back("unsubscribe: subscription id " + std::to_string(*id) +
                       " is not subscribed");
      continue;
    }
    drop_subscription(client, *id, it->second);
  }
}

void Core::Impl::drop_subscription(Client& client, std::uint32_t subscription,
                                   std::uint32_t channel) {
  client.subscriptions.erase(subscription);
  client.by_channel.erase(channel);
  if (auto s = subscribers.find(channel); s != subscribers.end() && --s->second == 0) {
    subscribers.erase(s);
  }
  // Nothing more is sent for it, queued or not: the client may reuse the id at once.
  std::deque<Queued> kept;
  for (Queued& q : client.queue) {
    if (q.subscription != subscription) {
      kept.push_back(std::move(q));
    }
  }
  client.queue.swap(kept);
}

void Core::Impl::send_status(const ConnectionPtr& con, const std::string& message) {
  {
    const std::lock_guard<std::mutex> lock(mutex);
    ++totals.protocol_errors;
  }
  // A client that sends garbage and never reads must not grow our buffer: its statuses are
  // only counted then.
  if (con->get_buffered_amount() < options.max_buffered_bytes) {
    std::error_code ec;
    ec = con->send(status_json(message), websocketpp::frame::opcode::text);
  }
}

void Core::Impl::schedule_flush(const std::shared_ptr<Client>& client) {
  asio::post(ws.get_io_service(), [this, weak = std::weak_ptr<Client>(client)] {
    if (auto c = weak.lock()) {
      flush(c);
    }
  });
}

void Core::Impl::flush(const std::shared_ptr<Client>& client) {
  std::error_code ec;
  const ConnectionPtr con = ws.get_con_from_hdl(client->hdl, ec);
  std::vector<std::uint8_t> frame;
  for (std::size_t sent = 0;; ++sent) {
    Queued next;
    {
      const std::lock_guard<std::mutex> lock(mutex);
      if (client->closed || ec) {
        client->flush_scheduled = false;
        return;
      }
      if (client->queue.empty()) {
        client->flush_scheduled = false;
        return;
      }
      if (sent == kFlushBatch) {
        schedule_flush(client);  // the others' turn; flush_scheduled stays set
        return;
      }
      if (con->get_buffered_amount() >= options.max_buffered_bytes) {
        if (!client->retry) {
          client->retry = std::make_unique<asio::steady_timer>(ws.get_io_service());
        }
        client->retry->expires_after(kRetryPeriod);
        client->retry->async_wait(
            [this, weak = std::weak_ptr<Client>(client)](const std::error_code& e) {
              if (auto c = weak.lock(); c && !e) {
                flush(c);
              }
            });
        return;
      }
      next = std::move(client->queue.front());
      client->queue.pop_front();
      ++client->stats.sent;
      ++totals.messages_sent;
    }
    const std::vector<std::uint8_t>& payload = *next.payload;
    frame.resize(kHeaderBytes + payload.size());
    frame[0] = kOpMessageData;
    for (int i = 0; i < 4; ++i) {
      frame[1 + i] = static_cast<std::uint8_t>(next.subscription >> (8 * i));
    }
    for (int i = 0; i < 8; ++i) {
      frame[5 + i] = static_cast<std::uint8_t>(next.log_time_ns >> (8 * i));
    }
    std::copy(payload.begin(), payload.end(), frame.begin() + kHeaderBytes);
    ec = con->send(frame.data(), frame.size(), websocketpp::frame::opcode::binary);
    if (ec) {
      return;  // closing: on_close clears the queue
    }
  }
}

Core::Core(ServerOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {
  impl_->start();
}

Core::~Core() {
  stop();
}

std::uint16_t Core::port() const noexcept {
  return impl_->port;
}

std::uint32_t Core::add_channel(ChannelSpec channel) {
  Impl& m = *impl_;
  std::uint32_t id = 0;
  {
    const std::lock_guard<std::mutex> lock(m.mutex);
    id = m.next_channel_id++;
  }
  // Registered and advertised on the asio thread, so that a connection opening meanwhile gets
  // it exactly once (in its first advertise or in this one).
  asio::post(m.ws.get_io_service(), [&m, id, spec = std::move(channel)]() mutable {
    std::vector<Hdl> open;
    const std::string advertise =
        Json{{"op", "advertise"}, {"channels", Json::array({channel_json(id, spec)})}}.dump();
    {
      const std::lock_guard<std::mutex> lock(m.mutex);
      m.channels.emplace(id, std::move(spec));
      for (const auto& [hdl, client] : m.clients) {
        open.push_back(hdl);
      }
    }
    std::error_code ec;
    for (const Hdl& hdl : open) {
      m.ws.send(hdl, advertise, websocketpp::frame::opcode::text, ec);
    }
  });
  return id;
}

void Core::remove_channel(std::uint32_t id) {
  Impl& m = *impl_;
  asio::post(m.ws.get_io_service(), [&m, id] {
    std::vector<Hdl> open;
    {
      const std::lock_guard<std::mutex> lock(m.mutex);
      if (m.channels.erase(id) == 0) {
        return;
      }
      for (const auto& [hdl, client] : m.clients) {
        if (auto s = client->by_channel.find(id); s != client->by_channel.end()) {
          m.drop_subscription(*client, s->second, id);
        }
        open.push_back(hdl);
      }
    }
    const std::string unadvertise =
        Json{{"op", "unadvertise"}, {"channelIds", Json::array({id})}}.dump();
    std::error_code ec;
    for (const Hdl& hdl : open) {
      m.ws.send(hdl, unadvertise, websocketpp::frame::opcode::text, ec);
    }
  });
}

bool Core::has_subscribers(std::uint32_t id) const {
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->subscribers.count(id) != 0;
}

void Core::publish(std::uint32_t channel, std::uint64_t log_time_ns, const std::uint8_t* data,
                   std::size_t size) {
  Impl& m = *impl_;
  std::vector<std::shared_ptr<Client>> wake;
  {
    const std::lock_guard<std::mutex> lock(m.mutex);
    if (m.stopping || m.subscribers.count(channel) == 0) {
      return;
    }
    // One copy, shared by every subscriber's queue.
    auto payload = std::make_shared<const std::vector<std::uint8_t>>(data, data + size);
    for (const auto& [hdl, client] : m.clients) {
      const auto s = client->by_channel.find(channel);
      if (s == client->by_channel.end()) {
        continue;
      }
      if (m.options.queue_messages == 0) {
        ++client->stats.dropped;
        ++m.totals.messages_dropped;
        continue;
      }
      if (client->queue.size() >= m.options.queue_messages) {
        client->queue.pop_front();
        ++client->stats.dropped;
        ++m.totals.messages_dropped;
      }
      client->queue.push_back(Queued{s->second, log_time_ns, payload});
      if (!client->flush_scheduled) {
        client->flush_scheduled = true;
        wake.push_back(client);
      }
    }
  }
  for (const auto& client : wake) {
    m.schedule_flush(client);
  }
}

ServerStats Core::stats() const {
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  ServerStats out = impl_->totals;
  out.clients_now = impl_->clients.size();
  for (const auto& [hdl, client] : impl_->clients) {
    ClientStats c = client->stats;
    c.subscriptions = client->subscriptions.size();
    c.queued = client->queue.size();
    out.clients.push_back(std::move(c));
  }
  return out;
}

void Core::stop() {
  impl_->stop();
}

}  // namespace fuzzynav::server::viz::detail
