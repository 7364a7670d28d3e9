#include "tests/viz/ws_test_client.hpp"

#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>
#include <websocketpp/client.hpp>
#include <websocketpp/config/asio_no_tls_client.hpp>

namespace fuzzynav::testing {

namespace {
using Client = websocketpp::client<websocketpp::config::asio_client>;
}

struct WsTestClient::Impl {
  Client client;
  Client::connection_ptr con;
  std::thread thread;
  mutable std::mutex mutex;
  std::condition_variable changed;
  std::deque<Frame> frames;
  bool open = false;
  bool ended = false;  // failed or closed
  bool failed = false;
  int http_status = 0;
  int close_code = 0;
  std::string subprotocol;

  template <class Pred>
  bool wait(std::chrono::milliseconds timeout, Pred pred) {
    std::unique_lock<std::mutex> lock(mutex);
    return changed.wait_for(lock, timeout, pred);
  }
};

WsTestClient::WsTestClient(std::uint16_t port, std::string resource,
                           std::vector<std::string> subprotocols)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.client.clear_access_channels(websocketpp::log::alevel::all);
  m.client.clear_error_channels(websocketpp::log::elevel::all);
  m.client.init_asio();
  m.client.set_max_message_size(64 << 20);
  auto on_end = [&m](websocketpp::connection_hdl hdl, bool failed) {
    auto con = m.client.get_con_from_hdl(hdl);
    const std::lock_guard<std::mutex> lock(m.mutex);
    m.ended = true;
    m.failed = failed;
    m.http_status = static_cast<int>(con->get_response().get_status_code());
    m.close_code = static_cast<int>(con->get_remote_close_code());
    m.changed.notify_all();
  };
  m.client.set_open_handler([&m](websocketpp::connection_hdl hdl) {
    auto con = m.client.get_con_from_hdl(hdl);
    const std::lock_guard<std::mutex> lock(m.mutex);
    m.open = true;
    m.http_status = static_cast<int>(con->get_response().get_status_code());
    // websocketpp's client does not record the server's choice: the response header is it.
    m.subprotocol = con->get_response_header("Sec-WebSocket-Protocol");
    m.changed.notify_all();
  });
  m.client.set_fail_handler([on_end](websocketpp::connection_hdl hdl) { on_end(hdl, true); });
  m.client.set_close_handler([on_end](websocketpp::connection_hdl hdl) { on_end(hdl, false); });
  m.client.set_message_handler([&m](websocketpp::connection_hdl, Client::message_ptr msg) {
    const std::lock_guard<std::mutex> lock(m.mutex);
    m.frames.push_back(
        Frame{msg->get_opcode() == websocketpp::frame::opcode::binary, msg->get_payload()});
    m.changed.notify_all();
  });
  std::error_code ec;
  m.con = m.client.get_connection("ws://127.0.0.1:" + std::to_string(port) + resource, ec);
  if (ec) {
    m.ended = m.failed = true;
    return;
  }
  for (const std::string& p : subprotocols) {
    m.con->add_subprotocol(p, ec);
  }
  m.client.connect(m.con);
  m.thread = std::thread([&m] { m.client.run(); });
}

WsTestClient::~WsTestClient() {
  Impl& m = *impl_;
  if (m.thread.joinable()) {
    // Whatever state the connection is in: stop the loop, which ends the connection.
    m.client.stop();
    m.thread.join();
  }
}

bool WsTestClient::wait_open(std::chrono::milliseconds timeout) {
  return impl_->wait(timeout, [this] { return impl_->open || impl_->ended; }) && impl_->open &&
         !impl_->failed;
}

bool WsTestClient::wait_closed(std::chrono::milliseconds timeout) {
  return impl_->wait(timeout, [this] { return impl_->ended; });
}

std::optional<WsTestClient::Frame> WsTestClient::next(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(impl_->mutex);
  if (!impl_->changed.wait_for(lock, timeout, [this] { return !impl_->frames.empty(); })) {
    return std::nullopt;
  }
  Frame f = std::move(impl_->frames.front());
  impl_->frames.pop_front();
  return f;
}

std::size_t WsTestClient::pending() const {
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->frames.size();
}

// Sends run on the client's asio thread: websocketpp's connection is not meant to be driven
// from two threads (and TSan would say so).
void WsTestClient::send_text(const std::string& text) {
  asio::post(impl_->client.get_io_service(), [m = impl_.get(), text] {
    std::error_code ec;
    ec = m->con->send(text, websocketpp::frame::opcode::text);
  });
}

void WsTestClient::send_binary(const std::string& bytes) {
  asio::post(impl_->client.get_io_service(), [m = impl_.get(), bytes] {
    std::error_code ec;
    ec = m->con->send(bytes, websocketpp::frame::opcode::binary);
  });
}

void WsTestClient::close() {
  asio::post(impl_->client.get_io_service(), [m = impl_.get()] {
    std::error_code ec;
    m->con->close(websocketpp::close::status::normal, "bye", ec);
  });
}

bool WsTestClient::failed() const {
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->failed;
}

int WsTestClient::http_status() const {
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->http_status;
}

int WsTestClient::close_code() const {
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->close_code;
}

std::string WsTestClient::subprotocol() const {
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->subprotocol;
}

}  // namespace fuzzynav::testing
