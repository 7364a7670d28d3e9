#pragma once
// The websocketpp side of FoxgloveServer (foxglove_server.hpp), behind a C++17 interface:
// ws_core.cpp is compiled as C++17 (websocketpp 0.8.2 is not valid C++20), the public class
// forwards to it.
#include <cstddef>
#include <cstdint>
#include <memory>

#include "server/viz/viz_types.hpp"

namespace fuzzynav::server::viz::detail {

class Core {
 public:
  explicit Core(ServerOptions options);  // binds, starts the thread; throws std::runtime_error
  ~Core();
  Core(const Core&) = delete;
  Core& operator=(const Core&) = delete;

  std::uint16_t port() const noexcept;
  std::uint32_t add_channel(ChannelSpec channel);
  void remove_channel(std::uint32_t id);
  bool has_subscribers(std::uint32_t id) const;
  void publish(std::uint32_t channel, std::uint64_t log_time_ns, const std::uint8_t* data,
               std::size_t size);
  ServerStats stats() const;
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fuzzynav::server::viz::detail
