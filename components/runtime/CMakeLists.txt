# The runtime room. Each folder is one kind of target:
#   transport/             tandem_transport_api (the neutral headers) and tandem_transport (the
#                          factory, QoS loader, topic table, bus self-check), plus its tools
#   transports/<vendor>/   tandem_transport_<vendor>: one backend per vendor (local, fastdds,
#                          cyclonedds); vendor headers and vendor facts live only there
#   executors/             tandem_executors: the component contract, ports and the lock-step
#                          and asynchronous executors (vendor-free: the transport API only)
# The backends come before the factory that links them; tandem_transport_api is an INTERFACE
# target, so the backends may name it before it is defined.
add_subdirectory(transports/local)
if(TANDEM_WITH_FASTDDS)
  add_subdirectory(transports/fastdds)
endif()
if(TANDEM_WITH_CYCLONEDDS)
  add_subdirectory(transports/cyclonedds)
endif()
add_subdirectory(transport)
add_subdirectory(executors)
