# fuzzynav::server_lifecycle — supervisor: signals, sd_notify, reload, RT settings, event logging.
add_library(fuzzynav_server_lifecycle STATIC
  systemd_notifier.cpp signal_watch.cpp event_logger.cpp realtime.cpp service.cpp)
add_library(fuzzynav::server_lifecycle ALIAS fuzzynav_server_lifecycle)
target_link_libraries(fuzzynav_server_lifecycle
  PUBLIC fuzzynav::server_control fuzzynav::server_config fuzzynav::transport
  PRIVATE spdlog::spdlog PkgConfig::SYSTEMD fuzzynav::options)
