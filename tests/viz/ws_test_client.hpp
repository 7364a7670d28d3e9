#pragma once
// A websocketpp client for the tests of server/viz, behind a C++17 interface (websocketpp 0.8.2
// does not parse as C++20; ws_test_client.cpp is built as C++17). Each client runs its own asio
// thread; every wait is bounded.
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace fuzzynav::testing {

class WsTestClient {
 public:
  struct Frame {
    bool binary = false;
    std::string data;
  };

  // Connects to ws://127.0.0.1:PORT<resource>, offering `subprotocols` (none: no header).
  explicit WsTestClient(std::uint16_t port, std::string resource = "/",
                        std::vector<std::string> subprotocols = {"foxglove.websocket.v1"});
  ~WsTestClient();
  WsTestClient(const WsTestClient&) = delete;
  WsTestClient& operator=(const WsTestClient&) = delete;

  // True once open; false when the handshake failed or `timeout` passed.
  bool wait_open(std::chrono::milliseconds timeout = std::chrono::seconds(5));
  // True once the connection is closed (after a close handshake or a failure).
  bool wait_closed(std::chrono::milliseconds timeout = std::chrono::seconds(5));
  // The next received frame; nullopt after `timeout`.
  std::optional<Frame> next(std::chrono::milliseconds timeout = std::chrono::seconds(5));
  std::size_t pending() const;  // frames received and not yet taken

  void send_text(const std::string& text);
  void send_binary(const std::string& bytes);
  void close();

  bool failed() const;
  int http_status() const;  // the handshake response's status (0: none)
  int close_code() const;   // the server's close code (0: none)
  std::string subprotocol() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fuzzynav::testing
