// fuzzynav-viz's Foxglove WebSocket server (issue 21) on loopback: the protocol as a
// websocketpp client sees it, bad input, limits, a stalled reader (a raw socket that completes
// the upgrade and never reads) and the plain HTTP side. Port 0 everywhere; every wait bounded.
#include "server/viz/foxglove_server.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/support/wait_until.hpp"
#include "tests/viz/ws_test_client.hpp"

namespace fuzzynav::server::viz {
namespace {

using fuzzynav::testing::wait_until;
using fuzzynav::testing::WsTestClient;
using Json = nlohmann::json;
using std::chrono::milliseconds;
using std::chrono::seconds;

ServerOptions loopback_options() {
  ServerOptions o;
  o.port = 0;
  return o;
}

ChannelSpec json_channel(const std::string& topic) {
  return ChannelSpec{topic, "json", "fuzzynav.Test", R"({"type":"object"})", "jsonschema"};
}

// The next frame, which must be a JSON text message.
Json next_json(WsTestClient& c, milliseconds timeout = seconds(5)) {
  const auto f = c.next(timeout);
  if (!f) {
    ADD_FAILURE() << "no message within " << timeout.count() << " ms";
    return Json{};
  }
  if (f->binary) {
    ADD_FAILURE() << "expected a text message, got a binary one";
    return Json{};
  }
  return Json::parse(f->data);
}

// Opens a client and takes its serverInfo and first advertise; returns the advertise.
Json connect_client(WsTestClient& c) {
  EXPECT_TRUE(c.wait_open());
  const Json info = next_json(c);
  EXPECT_EQ(info.value("op", ""), "serverInfo");
  const Json adv = next_json(c);
  EXPECT_EQ(adv.value("op", ""), "advertise");
  return adv;
}

std::string subscribe_json(std::uint32_t id, std::uint32_t channel) {
  return Json{{"op", "subscribe"}, {"subscriptions", {{{"id", id}, {"channelId", channel}}}}}
      .dump();
}

// Waits until the server has taken `n` subscriptions in all (they are processed on its thread).
bool wait_subscriptions(const FoxgloveServer& s, std::size_t n) {
  return wait_until(
      [&] {
        std::size_t total = 0;
        for (const auto& c : s.stats().clients) {
          total += c.subscriptions;
        }
        return total == n;
      },
      seconds(5));
}

std::vector<std::uint8_t> bytes_of(const std::string& s) {
  return {s.begin(), s.end()};
}

// "m<k>" (built by append: GCC 12 warns falsely, -Wrestrict, on "m" + std::to_string(k)).
std::string numbered(int k) {
  std::string s = "m";
  s.append(std::to_string(k));
  return s;
}

struct MessageData {
  std::uint32_t subscription = 0;
  std::uint64_t log_time_ns = 0;
  std::string payload;
};

std::optional<MessageData> parse_message_data(const WsTestClient::Frame& f) {
  if (!f.binary || f.data.size() < 13 || static_cast<std::uint8_t>(f.data[0]) != 0x01) {
    return std::nullopt;
  }
  MessageData m;
  for (int i = 0; i < 4; ++i) {
    m.subscription |= static_cast<std::uint32_t>(static_cast<std::uint8_t>(f.data[1 + i]))
                      << (8 * i);
  }
  for (int i = 0; i < 8; ++i) {
    m.log_time_ns |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(f.data[5 + i]))
                     << (8 * i);
  }
  m.payload = f.data.substr(13);
  return m;
}

// --- raw TCP ---------------------------------------------------------------------------

class RawSocket {
 public:
  explicit RawSocket(std::uint16_t port, int rcvbuf = 0) : fd_(::socket(AF_INET, SOCK_STREAM, 0)) {
    if (fd_ < 0) {
      throw std::runtime_error("socket");
    }
    if (rcvbuf > 0) {
      // Before connect, so that the advertised window stays this small.
      ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
    }
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
      throw std::runtime_error("connect");
    }
  }
  ~RawSocket() { ::close(fd_); }
  RawSocket(const RawSocket&) = delete;
  RawSocket& operator=(const RawSocket&) = delete;

  void send_all(const std::string& data) const {
    std::size_t done = 0;
    while (done < data.size()) {
      const ssize_t n = ::send(fd_, data.data() + done, data.size() - done, MSG_NOSIGNAL);
      if (n <= 0) {
        throw std::runtime_error("send");
      }
      done += static_cast<std::size_t>(n);
    }
  }
  // Reads until `stop` says the data is complete, the peer closes or `timeout` passes.
  template <class Stop>
  std::string read_until(Stop stop, milliseconds timeout) const {
    std::string out;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!stop(out)) {
      const auto left =
          std::chrono::duration_cast<milliseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) {
        break;
      }
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) {
        break;
      }
      std::array<char, 4096> buf{};
      const ssize_t n = ::recv(fd_, buf.data(), buf.size(), 0);
      if (n <= 0) {
        break;
      }
      out.append(buf.data(), static_cast<std::size_t>(n));
    }
    return out;
  }
  std::uint16_t local_port() const {
    sockaddr_in a{};
    socklen_t len = sizeof a;
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
    return ntohs(a.sin_port);
  }

 private:
  int fd_;
};

struct HttpReply {
  int status = 0;
  std::string head;  // status line and headers, lower-cased
  std::string body;
};

HttpReply http_request(std::uint16_t port, const std::string& method, const std::string& target) {
  RawSocket s(port);
  s.send_all(method + " " + target + " HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
             "\r\nConnection: close\r\nContent-Length: 0\r\n\r\n");
  // The server closes the connection after its answer.
  const std::string raw = s.read_until([](const std::string&) { return false; }, seconds(5));
  HttpReply r;
  const std::size_t end = raw.find("\r\n\r\n");
  if (raw.size() < 12 || end == std::string::npos) {
    return r;
  }
  r.status = std::stoi(raw.substr(9, 3));
  r.head = raw.substr(0, end);
  for (char& c : r.head) {
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  r.body = raw.substr(end + 4);
  return r;
}

std::string upgrade_request(std::uint16_t port, const std::string& subprotocol) {
  return "GET / HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
         "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
         "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n" +
         (subprotocol.empty() ? "" : "Sec-WebSocket-Protocol: " + subprotocol + "\r\n") + "\r\n";
}

// A masked client text frame (RFC 6455 5.3: a client masks every frame).
std::string masked_text_frame(const std::string& text) {
  std::string f;
  f.push_back(static_cast<char>(0x81));
  if (text.size() < 126) {
    f.push_back(static_cast<char>(0x80 | text.size()));
  } else {
    f.push_back(static_cast<char>(0x80 | 126));
    f.push_back(static_cast<char>(text.size() >> 8));
    f.push_back(static_cast<char>(text.size() & 0xff));
  }
  const std::array<std::uint8_t, 4> mask = {0x12, 0x34, 0x56, 0x78};
  for (const std::uint8_t m : mask) {
    f.push_back(static_cast<char>(m));
  }
  for (std::size_t i = 0; i < text.size(); ++i) {
    f.push_back(static_cast<char>(static_cast<std::uint8_t>(text[i]) ^ mask[i % 4]));
  }
  return f;
}

// --- the protocol ----------------------------------------------------------------------

TEST(FoxgloveServer, ConnectSendsServerInfoThenAdvertise) {
  FoxgloveServer server(loopback_options());
  ASSERT_NE(server.port(), 0);
  const std::uint32_t a = server.add_channel(json_channel("/fuzzynav/robots"));
  const std::uint32_t b = server.add_channel(ChannelSpec{
      "/robot1/cycle", "cdr", "fuzzynav_msgs/msg/PlannerCycle", "uint32 seq", "ros2msg"});
  WsTestClient c(server.port());
  ASSERT_TRUE(c.wait_open());
  EXPECT_EQ(c.subprotocol(), "foxglove.websocket.v1");
  const Json info = next_json(c);
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["name"], "fuzzynav-viz");
  EXPECT_TRUE(info["capabilities"].is_array());
  EXPECT_TRUE(info["capabilities"].empty());
  EXPECT_TRUE(info["metadata"].is_object());
  EXPECT_TRUE(info["sessionId"].is_string());
  const Json adv = next_json(c);
  ASSERT_EQ(adv["op"], "advertise");
  ASSERT_EQ(adv["channels"].size(), 2U);
  const Json& ca = adv["channels"][0];
  EXPECT_EQ(ca["id"], a);
  EXPECT_EQ(ca["topic"], "/fuzzynav/robots");
  EXPECT_EQ(ca["encoding"], "json");
  EXPECT_EQ(ca["schemaName"], "fuzzynav.Test");
  EXPECT_EQ(ca["schema"], R"({"type":"object"})");
  EXPECT_EQ(ca["schemaEncoding"], "jsonschema");
  const Json& cb = adv["channels"][1];
  EXPECT_EQ(cb["id"], b);
  EXPECT_EQ(cb["encoding"], "cdr");
  EXPECT_EQ(cb["schemaEncoding"], "ros2msg");
  EXPECT_TRUE(wait_until([&] { return server.stats().clients_now == 1; }, seconds(5)));
  EXPECT_EQ(server.stats().clients_total, 1U);
}

TEST(FoxgloveServer, SubscribeDeliversMessageDataFrames) {
  FoxgloveServer server(loopback_options());
  const std::uint32_t ch = server.add_channel(json_channel("/a"));
  const std::uint32_t other = server.add_channel(json_channel("/b"));
  WsTestClient c(server.port());
  connect_client(c);
  EXPECT_FALSE(server.has_subscribers(ch));
  c.send_text(subscribe_json(0xA1B2C3D4U, ch));
  ASSERT_TRUE(wait_until([&] { return server.has_subscribers(ch); }, seconds(5)));
  EXPECT_FALSE(server.has_subscribers(other));
  const std::string payload = R"({"x":1})";
  const std::uint64_t t = 0x0102030405060708ULL;
  server.publish(other, 1, bytes_of("not for us"));
  server.publish(ch, t, bytes_of(payload));
  const auto f = c.next();
  ASSERT_TRUE(f.has_value());
  ASSERT_TRUE(f->binary);
  // The exact layout: opcode 0x01, uint32 subscription id, uint64 log time, all little-endian.
  const std::string expected =
      std::string("\x01\xD4\xC3\xB2\xA1\x08\x07\x06\x05\x04\x03\x02\x01", 13) + payload;
  EXPECT_EQ(f->data, expected);
  EXPECT_FALSE(c.next(milliseconds(200)).has_value());  // nothing from the other channel
  EXPECT_TRUE(wait_until([&] { return server.stats().messages_sent == 1; }, seconds(5)));
}

TEST(FoxgloveServer, UnsubscribeStopsFrames) {
  FoxgloveServer server(loopback_options());
  const std::uint32_t ch = server.add_channel(json_channel("/a"));
  WsTestClient c(server.port());
  connect_client(c);
  c.send_text(subscribe_json(7, ch));
  ASSERT_TRUE(wait_until([&] { return server.has_subscribers(ch); }, seconds(5)));
  server.publish(ch, 1, bytes_of("one"));
  const auto f = c.next();
  ASSERT_TRUE(f && parse_message_data(*f));
  EXPECT_EQ(parse_message_data(*f)->payload, "one");
  c.send_text(R"({"op":"unsubscribe","subscriptionIds":[7]})");
  ASSERT_TRUE(wait_until([&] { return !server.has_subscribers(ch); }, seconds(5)));
  server.publish(ch, 2, bytes_of("two"));
  EXPECT_FALSE(c.next(milliseconds(300)).has_value());
  // The id may be used again after unsubscribing.
  c.send_text(subscribe_json(7, ch));
  ASSERT_TRUE(wait_until([&] { return server.has_subscribers(ch); }, seconds(5)));
  server.publish(ch, 3, bytes_of("three"));
  const auto g = c.next();
  ASSERT_TRUE(g && parse_message_data(*g));
  EXPECT_EQ(parse_message_data(*g)->subscription, 7U);
  EXPECT_EQ(parse_message_data(*g)->log_time_ns, 3U);
  EXPECT_EQ(server.stats().protocol_errors, 0U);
}

TEST(FoxgloveServer, ChannelAddedLaterIsAdvertisedAndRemovedUnadvertised) {
  FoxgloveServer server(loopback_options());
  WsTestClient c(server.port());
  const Json first = connect_client(c);
  EXPECT_TRUE(first["channels"].empty());
  const std::uint32_t ch = server.add_channel(json_channel("/late"));
  const Json adv = next_json(c);
  ASSERT_EQ(adv["op"], "advertise");
  ASSERT_EQ(adv["channels"].size(), 1U);
  EXPECT_EQ(adv["channels"][0]["id"], ch);
  EXPECT_EQ(adv["channels"][0]["topic"], "/late");
  c.send_text(subscribe_json(1, ch));
  ASSERT_TRUE(wait_until([&] { return server.has_subscribers(ch); }, seconds(5)));
  server.remove_channel(ch);
  const Json un = next_json(c);
  EXPECT_EQ(un["op"], "unadvertise");
  EXPECT_EQ(un["channelIds"], Json::array({ch}));
  EXPECT_TRUE(wait_until([&] { return !server.has_subscribers(ch); }, seconds(5)));
  server.publish(ch, 1, bytes_of("gone"));
  EXPECT_FALSE(c.next(milliseconds(200)).has_value());
  // A later client does not see it.
  WsTestClient d(server.port());
  EXPECT_TRUE(connect_client(d)["channels"].empty());
}

TEST(FoxgloveServer, BadInputGetsStatusErrorAndConnectionKeepsWorking) {
  FoxgloveServer server(loopback_options());
  const std::uint32_t ch = server.add_channel(json_channel("/a"));
  WsTestClient c(server.port());
  connect_client(c);
  c.send_text(subscribe_json(1, ch));
  ASSERT_TRUE(wait_until([&] { return server.has_subscribers(ch); }, seconds(5)));
  const std::vector<std::string> bad = {
      "{not json",
      "",
      "[1,2,3]",
      "42",
      R"("subscribe")",
      R"({"subscriptions":[]})",
      R"({"op":7})",
      R"({"op":"nope"})",
      R"({"op":"getParameters","parameterNames":[]})",
      R"({"op":"advertise","channels":[]})",
      R"({"op":"subscribe"})",
      R"({"op":"subscribe","subscriptions":{}})",
      R"({"op":"subscribe","subscriptions":[5]})",
      R"({"op":"subscribe","subscriptions":[{"id":2}]})",
      R"({"op":"subscribe","subscriptions":[{"id":"2","channelId":1}]})",
      R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})",
      R"({"op":"subscribe","subscriptions":[{"id":4294967296,"channelId":1}]})",
      R"({"op":"subscribe","subscriptions":[{"id":1.5,"channelId":1}]})",
      R"({"op":"subscribe","subscriptions":[{"id":2,"channelId":999}]})",
      subscribe_json(1, ch),  // duplicate subscription id
      subscribe_json(3, ch),  // the channel is already subscribed
      R"({"op":"unsubscribe"})",
      R"({"op":"unsubscribe","subscriptionIds":"1"})",
      R"({"op":"unsubscribe","subscriptionIds":[99]})",
      R"({"op":"unsubscribe","subscriptionIds":[null]})",
      std::string(20000, '[') + std::string(20000, ']'),  // deep nesting (well-formed)
      std::string(20000, '['),                            // deep nesting, unterminated
  };
  std::uint64_t expected_errors = 0;
  for (const std::string& msg : bad) {
    SCOPED_TRACE(msg.substr(0, 80));
    c.send_text(msg);
    const Json status = next_json(c);
    EXPECT_EQ(status.value("op", ""), "status");
    EXPECT_EQ(status.value("level", -1), 2);
    EXPECT_FALSE(status.value("message", "").empty());
    ++expected_errors;
  }
  c.send_binary(std::string("\x01\x01\x00\x00\x00hello", 10));  // client message data
  Json status = next_json(c);
  EXPECT_EQ(status.value("op", ""), "status");
  EXPECT_NE(status.value("message", "").find("clientPublish"), std::string::npos);
  ++expected_errors;
  // The unknown-channel message says which one.
  c.send_text(R"({"op":"subscribe","subscriptions":[{"id":2,"channelId":12345}]})");
  status = next_json(c);
  EXPECT_NE(status.value("message", "").find("12345"), std::string::npos);
  ++expected_errors;
  // Still subscribed, still served.
  server.publish(ch, 42, bytes_of("still here"));
  const auto f = c.next();
  ASSERT_TRUE(f && parse_message_data(*f));
  EXPECT_EQ(parse_message_data(*f)->subscription, 1U);
  EXPECT_EQ(parse_message_data(*f)->payload, "still here");
  const ServerStats s = server.stats();
  EXPECT_EQ(s.protocol_errors, expected_errors);
  EXPECT_EQ(s.clients_now, 1U);
}

TEST(FoxgloveServer, OversizedFrameClosesWith1009OthersKeepWorking) {
  ServerOptions o = loopback_options();
  o.max_incoming_bytes = 4096;
  FoxgloveServer server(o);
  const std::uint32_t ch = server.add_channel(json_channel("/a"));
  WsTestClient big(server.port());
  WsTestClient good(server.port());
  connect_client(big);
  connect_client(good);
  good.send_text(subscribe_json(1, ch));
  ASSERT_TRUE(wait_until([&] { return server.has_subscribers(ch); }, seconds(5)));
  big.send_text(R"({"op":"nope","pad":")" + std::string(8192, 'x') + "\"}");
  ASSERT_TRUE(big.wait_closed());
  EXPECT_EQ(big.close_code(), 1009);
  EXPECT_TRUE(wait_until([&] { return server.stats().oversized_frames == 1; }, seconds(5)));
  EXPECT_EQ(server.stats().protocol_errors, 1U);
  server.publish(ch, 5, bytes_of("ok"));
  const auto f = good.next();
  ASSERT_TRUE(f && parse_message_data(*f));
  EXPECT_EQ(parse_message_data(*f)->payload, "ok");
  WsTestClient later(server.port());
  connect_client(later);
}

TEST(FoxgloveServer, SubprotocolRequired) {
  FoxgloveServer server(loopback_options());
  {
    WsTestClient none(server.port(), "/", {});
    EXPECT_FALSE(none.wait_open());
    EXPECT_EQ(none.http_status(), 400);
  }
  {
    WsTestClient other(server.port(), "/", {"chat", "foxglove.websocket.v2"});
    EXPECT_FALSE(other.wait_open());
    EXPECT_EQ(other.http_status(), 400);
  }
  EXPECT_EQ(server.stats().refused_subprotocol, 2U);
  EXPECT_EQ(server.stats().clients_total, 0U);
  // foxglove.sdk.v1 is accepted; a client offering something else first still gets ours.
  WsTestClient sdk(server.port(), "/", {"chat", "foxglove.sdk.v1"});
  connect_client(sdk);
  EXPECT_EQ(sdk.subprotocol(), "foxglove.sdk.v1");
  WsTestClient v1(server.port(), "/", {"foxglove.websocket.v1", "foxglove.sdk.v1"});
  connect_client(v1);
  EXPECT_EQ(v1.subprotocol(), "foxglove.websocket.v1");
}

TEST(FoxgloveServer, TokenRequiredForWebSocketAndPage) {
  ServerOptions o = loopback_options();
  o.token = "s3cr%t";
  FoxgloveServer server(o);
  {
    WsTestClient missing(server.port(), "/");
    EXPECT_FALSE(missing.wait_open());
    EXPECT_EQ(missing.http_status(), 401);
  }
  {
    WsTestClient wrong(server.port(), "/?token=s3cr%25x");
    EXPECT_FALSE(wrong.wait_open());
    EXPECT_EQ(wrong.http_status(), 401);
  }
  {
    WsTestClient prefix(server.port(), "/?token=s3cr");
    EXPECT_FALSE(prefix.wait_open());
    EXPECT_EQ(prefix.http_status(), 401);
  }
  WsTestClient right(server.port(), "/?x=1&token=s3cr%25t");
  connect_client(right);
  EXPECT_EQ(http_request(server.port(), "GET", "/").status, 401);
  EXPECT_EQ(http_request(server.port(), "GET", "/?token=nope").status, 401);
  const HttpReply page = http_request(server.port(), "GET", "/?token=s3cr%25t");
  EXPECT_EQ(page.status, 200);
  EXPECT_NE(page.head.find("content-type: text/html"), std::string::npos);
  // The assets hold no secret: the page loads them without the token.
  EXPECT_EQ(http_request(server.port(), "GET", "/app.js").status, 200);
  EXPECT_EQ(server.stats().refused_token, 5U);
}

TEST(FoxgloveServer, MaxClientsRefusedWith503) {
  ServerOptions o = loopback_options();
  o.max_clients = 2;
  FoxgloveServer server(o);
  auto a = std::make_unique<WsTestClient>(server.port());
  WsTestClient b(server.port());
  connect_client(*a);
  connect_client(b);
  {
    WsTestClient c(server.port());
    EXPECT_FALSE(c.wait_open());
    EXPECT_EQ(c.http_status(), 503);
  }
  EXPECT_EQ(server.stats().refused_full, 1U);
  // A place that frees up can be taken again.
  a->close();
  ASSERT_TRUE(a->wait_closed());
  ASSERT_TRUE(wait_until([&] { return server.stats().clients_now == 1; }, seconds(5)));
  WsTestClient d(server.port());
  connect_client(d);
}

TEST(FoxgloveServer, FiftyClientsAllReceive) {
  FoxgloveServer server(loopback_options());
  const std::uint32_t ch = server.add_channel(json_channel("/a"));
  constexpr int kClients = 50;
  constexpr int kMessages = 5;
  std::vector<std::unique_ptr<WsTestClient>> clients;
  for (int i = 0; i < kClients; ++i) {
    clients.push_back(std::make_unique<WsTestClient>(server.port()));
  }
  for (int i = 0; i < kClients; ++i) {
    connect_client(*clients[i]);
    clients[i]->send_text(subscribe_json(static_cast<std::uint32_t>(100 + i), ch));
  }
  ASSERT_TRUE(wait_subscriptions(server, kClients));
  EXPECT_EQ(server.stats().clients_now, static_cast<std::size_t>(kClients));
  for (int k = 0; k < kMessages; ++k) {
    server.publish(ch, static_cast<std::uint64_t>(k), bytes_of(numbered(k)));
  }
  for (int i = 0; i < kClients; ++i) {
    for (int k = 0; k < kMessages; ++k) {
      const auto f = clients[i]->next();
      ASSERT_TRUE(f.has_value()) << "client " << i << " message " << k;
      const auto m = parse_message_data(*f);
      ASSERT_TRUE(m.has_value());
      EXPECT_EQ(m->subscription, static_cast<std::uint32_t>(100 + i));
      EXPECT_EQ(m->log_time_ns, static_cast<std::uint64_t>(k));
      EXPECT_EQ(m->payload, numbered(k));
    }
  }
  EXPECT_EQ(server.stats().messages_dropped, 0U);
}

TEST(FoxgloveServer, StalledClientDoesNotBlockOthers) {
  ServerOptions o = loopback_options();
  o.queue_messages = 16;
  o.max_buffered_bytes = 64 << 10;
  FoxgloveServer server(o);
  const std::uint32_t ch = server.add_channel(json_channel("/a"));

  // The stalled one: a 4 KiB receive window, the upgrade, a subscribe, then never a read.
  RawSocket stalled(server.port(), 4096);
  stalled.send_all(upgrade_request(server.port(), "foxglove.websocket.v1"));
  const std::string head = stalled.read_until(
      [](const std::string& s) { return s.find("\r\n\r\n") != std::string::npos; }, seconds(5));
  ASSERT_EQ(head.rfind("HTTP/1.1 101", 0), 0U) << head;
  stalled.send_all(masked_text_frame(subscribe_json(1, ch)));

  WsTestClient good(server.port());
  connect_client(good);
  good.send_text(subscribe_json(2, ch));
  ASSERT_TRUE(wait_subscriptions(server, 2));

  constexpr int kMessages = 2000;
  const std::string payload(16 << 10, 'p');
  std::vector<std::uint8_t> bytes = bytes_of(payload);
  auto slowest = std::chrono::steady_clock::duration::zero();
  int received = 0;
  std::uint64_t last_seen = 0;
  for (int k = 1; k <= kMessages; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    server.publish(ch, static_cast<std::uint64_t>(k), bytes);
    slowest = std::max(slowest, std::chrono::steady_clock::now() - t0);
    // Takes what has arrived, so that the good client keeps reading.
    while (auto f = good.next(milliseconds(0))) {
      if (auto m = parse_message_data(*f)) {
        ++received;
        last_seen = m->log_time_ns;
      }
    }
  }
  // The newest message always reaches the reading client (its queue drops the oldest).
  const bool got_last = wait_until(
      [&] {
        while (auto f = good.next(milliseconds(0))) {
          if (auto m = parse_message_data(*f)) {
            ++received;
            last_seen = m->log_time_ns;
          }
        }
        return last_seen == kMessages;
      },
      seconds(20));
  EXPECT_TRUE(got_last) << "last seen " << last_seen << ", received " << received;
  // publish() never waits on the stalled client: were it to, this loop would not end (the
  // stalled socket is never read). Its slowest call is reported, not judged: a host stall on a
  // shared machine can take longer than any bound a test could set.
  RecordProperty(
      "slowest_publish_us",
      static_cast<int>(std::chrono::duration_cast<std::chrono::microseconds>(slowest).count()));

  const ServerStats s = server.stats();
  const std::string port_suffix = ":" + std::to_string(stalled.local_port());
  const ClientStats* st = nullptr;
  for (const ClientStats& c : s.clients) {
    if (c.remote.size() > port_suffix.size() &&
        c.remote.compare(c.remote.size() - port_suffix.size(), port_suffix.size(), port_suffix) ==
            0) {
      st = &c;
    }
  }
  ASSERT_NE(st, nullptr);
  EXPECT_GT(st->dropped, 0U);
  EXPECT_LE(st->queued, o.queue_messages);
  // What it got: at most its window, the kernel's send buffer and max_buffered_bytes' worth.
  EXPECT_LT(st->sent, static_cast<std::uint64_t>(kMessages));
  EXPECT_GE(s.messages_dropped, st->dropped);
  // stop() does not hang on it.
  const auto t0 = std::chrono::steady_clock::now();
  server.stop();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, seconds(5));
}

// --- HTTP ------------------------------------------------------------------------------

TEST(FoxgloveServer, HttpServesPageAssets404And405) {
  FoxgloveServer server(loopback_options());
  const HttpReply page = http_request(server.port(), "GET", "/");
  ASSERT_EQ(page.status, 200);
  EXPECT_NE(page.head.find("content-type: text/html"), std::string::npos);
  EXPECT_NE(page.head.find("cache-control: no-store"), std::string::npos);
  EXPECT_NE(page.head.find("content-security-policy: default-src 'self'"), std::string::npos);
  EXPECT_NE(page.head.find("connect-src 'self' ws://127.0.0.1:" + std::to_string(server.port())),
            std::string::npos);
  EXPECT_NE(page.body.find("<canvas id=\"world\""), std::string::npos);
  EXPECT_EQ(page.body.find("http://"), std::string::npos);  // no external resources
  EXPECT_EQ(page.body.find("https://"), std::string::npos);
  const HttpReply js = http_request(server.port(), "GET", "/app.js");
  EXPECT_EQ(js.status, 200);
  EXPECT_NE(js.head.find("content-type: text/javascript"), std::string::npos);
  EXPECT_NE(js.body.find("foxglove.websocket.v1"), std::string::npos);
  const HttpReply css = http_request(server.port(), "GET", "/style.css");
  EXPECT_EQ(css.status, 200);
  EXPECT_NE(css.head.find("content-type: text/css"), std::string::npos);
  EXPECT_EQ(http_request(server.port(), "GET", "/index.html").status, 200);
  EXPECT_EQ(http_request(server.port(), "GET", "/nope").status, 404);
  EXPECT_EQ(http_request(server.port(), "GET", "/../CMakeLists.txt").status, 404);
  EXPECT_EQ(http_request(server.port(), "POST", "/").status, 405);
  EXPECT_EQ(http_request(server.port(), "DELETE", "/app.js").status, 405);
}

// --- lifecycle -------------------------------------------------------------------------

TEST(FoxgloveServer, BindFailureThrows) {
  FoxgloveServer first(loopback_options());
  ServerOptions same = loopback_options();
  same.port = first.port();
  try {
    FoxgloveServer second(same);
    ADD_FAILURE() << "bound a port in use";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("127.0.0.1:" + std::to_string(first.port()) + ": ", 0),
              0U)
        << e.what();
  }
  ServerOptions bad = loopback_options();
  bad.address = "not-an-address";
  EXPECT_THROW(FoxgloveServer{bad}, std::runtime_error);
}

TEST(FoxgloveServer, StopIsIdempotentAndClosesClients) {
  auto server = std::make_unique<FoxgloveServer>(loopback_options());
  const std::uint32_t ch = server->add_channel(json_channel("/a"));
  WsTestClient c(server->port());
  connect_client(c);
  c.send_text(subscribe_json(1, ch));
  ASSERT_TRUE(wait_until([&] { return server->has_subscribers(ch); }, seconds(5)));
  server->stop();
  EXPECT_TRUE(c.wait_closed());
  EXPECT_EQ(c.close_code(), 1001);
  server->stop();
  server->publish(ch, 1, bytes_of("after stop"));  // ignored
  server->add_channel(json_channel("/b"));
  server.reset();
}

}  // namespace
}  // namespace fuzzynav::server::viz
