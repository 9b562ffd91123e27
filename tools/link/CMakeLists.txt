# The operator link's host tools (docs/link-tools.md): stickslip-operator, a
# scripted operator station, and stickslip-link-proxy, a fault-injecting
# proxy. Sockets and timers are Boost.Asio's (header-only); the frames are
# core/link's own codec, so the tools and the controller cannot disagree.
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)

# Shared by both tools and their tests: addresses, the transports (UDP,
# COBS over TCP), the fault injector, the script and the logs.
add_library(stickslip_link_tools STATIC
  endpoint.cpp
  fault_injector.cpp
  frame_link.cpp
  operator_script.cpp
  proxy_report.cpp
  return_log.cpp
)
target_link_libraries(stickslip_link_tools PUBLIC stickslip_tool_common Boost::headers Threads::Threads
                      PRIVATE stickslip_warnings)

add_executable(stickslip-operator operator_main.cpp operator_options.cpp)
target_link_libraries(stickslip-operator PRIVATE stickslip_link_tools stickslip_warnings)

add_executable(stickslip-link-proxy proxy_main.cpp proxy_options.cpp)
target_link_libraries(stickslip-link-proxy PRIVATE stickslip_link_tools stickslip_warnings)
