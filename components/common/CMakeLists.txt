# beatsync_common: clock, config, logging, command line, processes, statistics (no DDS).
beatsync_add_library(beatsync_common
  SOURCES src/clock.cpp src/clock_offset.cpp src/config.cpp src/fault_injection.cpp src/host_stall_probe.cpp src/logging.cpp src/node.cpp src/process.cpp src/session_key_memo.cpp src/shm_ports.cpp src/stats.cpp src/writer_authority.cpp
  DEPS yaml-cpp spdlog::spdlog CLI11::CLI11 Threads::Threads)
target_compile_definitions(beatsync_common PRIVATE
  BEATSYNC_DEFAULT_CONFIG_DIR="${BEATSYNC_DEFAULT_CONFIG_DIR}")

# beatsync_dds: the DDS helpers (participant from XML profiles, typed writer/reader, QoS events).
beatsync_add_library(beatsync_dds
  SOURCES src/dds/participant.cpp src/dds/endpoints.cpp src/dds/stream_event.cpp src/dds/security_matching_guard.cpp
    src/dds/security_session_keys.cpp src/dds/interposition.cpp
  DEPS beatsync_common fastrtps fastcdr ${CMAKE_DL_LIBS})
# Every program that links beatsync_dds exports the Fast DDS symbols that
# security_matching_guard.cpp and security_session_keys.cpp define, so that the library's own
# calls reach them (include/beatsync/common/dds/security_matching_guard.hpp and
# security_session_keys.hpp say why). GNU ld exports them already,
# since the library defines them too; the options say so rather than rely on it.
target_link_options(beatsync_dds INTERFACE
  "LINKER:--export-dynamic-symbol=_ZN8eprosima8fastrtps4rtps8security15SecurityManager23match_builtin_endpointsERKNS1_20ParticipantProxyDataE"
  "LINKER:--export-dynamic-symbol=_ZN8eprosima8fastrtps4rtps8security15SecurityManager36match_builtin_key_exchange_endpointsERKNS1_20ParticipantProxyDataE"
  "LINKER:--export-dynamic-symbol=_ZN8eprosima8fastrtps4rtps8security20AESGCMGMAC_Transform18compute_sessionkeyERSt5arrayIhLm32EEbRKS5_S8_ji")

# beatsync_health: every node's health sample (needs the IDL types).
beatsync_add_library(beatsync_health SOURCES src/dds/health.cpp src/dds/clock_sync.cpp DEPS beatsync_dds beatsync_idl)
