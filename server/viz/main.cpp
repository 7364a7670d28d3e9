// fuzzynav-viz — the live view (issue 21): reads every fuzzynav topic as a DDS viewer (the
// daemon's control path is untouched: this is another process) and serves, on one port, the
// Foxglove WebSocket protocol and a built-in page.
//   fuzzynav-viz [--config FILE] [--backend B] [--listen ADDR:PORT] [--token T | --token-file F]
#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <ctime>
#include <exception>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>

#include "server/transport/transport.hpp"
#include "server/transport/transport_config.hpp"
#include "server/viz/foxglove_server.hpp"
#include "server/viz/live_feed.hpp"

namespace {

using fuzzynav::server::transport::Role;
namespace viz = fuzzynav::server::viz;

constexpr int kExitUsage = 64;
constexpr int kExitConfig = 78;
std::atomic<bool> g_stop{false};

extern "C" void on_signal(int /*sig*/) {
  g_stop.store(true);
}

std::int64_t clock_ns(clockid_t id) {
  timespec ts{};
  ::clock_gettime(id, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// "ADDR:PORT", "[V6ADDR]:PORT" or ":PORT" (loopback). False when it is none of these.
bool parse_listen(const std::string& text, std::string& address, std::uint16_t& port) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon + 1 >= text.size()) {
    return false;
  }
  std::string host = text.substr(0, colon);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') {
    host = host.substr(1, host.size() - 2);
  }
  unsigned long value = 0;
  try {
    std::size_t used = 0;
    value = std::stoul(text.substr(colon + 1), &used);
    if (used != text.size() - colon - 1 || value > 65535) {
      return false;
    }
  } catch (const std::exception&) {
    return false;
  }
  address = host.empty() ? "127.0.0.1" : host;
  port = static_cast<std::uint16_t>(value);
  return true;
}

bool loopback(const std::string& address) {
  return address == "localhost" || address == "::1" || address.rfind("127.", 0) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "fuzzynav-viz: a live view of fuzzynavd's robots. Serves the Foxglove WebSocket protocol "
      "(foxglove.websocket.v1) and a built-in page on one port."};
  std::string config_path;
  std::string backend;
  std::string listen = "127.0.0.1:8765";
  std::string token;
  std::string token_file;
  viz::ServerOptions server_options;
  viz::FeedOptions feed_options;
  double poll_hz = 50.0;
  app.add_option("--config", config_path,
                 "fuzzynavd.yaml whose dds section to use (default: installed, then source)");
  app.add_option("--backend", backend, "fastdds or cyclonedds (default: the config's)")
      ->check(CLI::IsMember({"fastdds", "cyclonedds"}));
  app.add_option("--listen", listen,
                 "ADDR:PORT to serve on; loopback by default (port 0: any free port, printed)")
      ->capture_default_str();
  auto* token_opt = app.add_option("--token", token,
                                   "access token: clients must open ws://HOST:PORT/?token=TOKEN");
  app.add_option("--token-file", token_file, "read the access token from this file")
      ->excludes(token_opt)
      ->check(CLI::ExistingFile);
  app.add_option("--max-clients", server_options.max_clients, "connections served at once")
      ->capture_default_str()
      ->check(CLI::Range(1, 1024));
  app.add_option("--queue", server_options.queue_messages,
                 "messages queued per client; when full the oldest is dropped (counted)")
      ->capture_default_str()
      ->check(CLI::Range(4, 65536));
  app.add_option("--scan-rate", feed_options.scan_rate_hz,
                 "Hz, at most, per robot for scan, pose, tf and cmd_vel")
      ->capture_default_str()
      ->check(CLI::Range(0.5, 100.0));
  app.add_option("--expire", feed_options.expire_s, "s; a robot silent this long is forgotten")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 3600.0));
  CLI11_PARSE(app, argc, argv);

  if (!parse_listen(listen, server_options.address, server_options.port)) {
    std::cerr << "fuzzynav-viz: --listen " << listen << ": expected ADDR:PORT\n";
    return kExitUsage;
  }
  if (!token_file.empty()) {
    std::ifstream in(token_file);
    std::getline(in, token);
    if (token.empty()) {
      std::cerr << "fuzzynav-viz: " << token_file << ":1: the token file is empty\n";
      return kExitUsage;
    }
  }
  server_options.token = token;
  if (!loopback(server_options.address) && token.empty()) {
    std::cerr << "fuzzynav-viz: warning: serving on " << server_options.address
              << " without --token: anyone who reaches the port sees every robot\n";
  }

  ::signal(SIGINT, on_signal);
  ::signal(SIGTERM, on_signal);
  ::signal(SIGPIPE, SIG_IGN);
  try {
    auto options =
        fuzzynav::server::transport::load_transport_options(config_path, Role::kViewer, backend);
    auto transport = fuzzynav::server::transport::make_transport(options);
    transport->start();
    viz::FoxgloveServer server(server_options);
    viz::LiveFeed feed(transport->inbox(), server, feed_options);
    const std::string host = server_options.address.find(':') != std::string::npos
                                 ? "[" + server_options.address + "]"
                                 : server_options.address;
    const std::string suffix = token.empty() ? "" : "?token=" + token;
    std::cout << "fuzzynav-viz: page http://" << host << ":" << server.port() << "/" << suffix
              << "  Foxglove ws://" << host << ":" << server.port() << suffix << "  ("
              << transport->backend_name() << ", domain " << options.domain_id << ")" << std::endl;
    const auto period = std::chrono::duration<double>(1.0 / poll_hz);
    auto next = std::chrono::steady_clock::now();
    while (!g_stop.load()) {
      feed.poll(clock_ns(CLOCK_MONOTONIC), static_cast<std::uint64_t>(clock_ns(CLOCK_REALTIME)));
      next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
      const auto now = std::chrono::steady_clock::now();
      if (next < now) {
        next = now;  // a stall (suspended, overloaded): no burst of catch-up polls
      }
      std::this_thread::sleep_until(next);
    }
    const viz::ServerStats s = server.stats();
    const viz::FeedStats f = feed.stats();
    server.stop();
    transport->stop();
    std::cout << "fuzzynav-viz: stopped; robots seen " << f.robots_seen << ", messages "
              << f.messages << ", sent " << s.messages_sent << ", dropped " << s.messages_dropped
              << ", clients " << s.clients_total << ", protocol errors " << s.protocol_errors
              << std::endl;
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "fuzzynav-viz: " << e.what() << "\n";
    return kExitConfig;
  }
}
