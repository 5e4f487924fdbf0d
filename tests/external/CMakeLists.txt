# Independent external obstacle sources (issue 11): small programs built from
# idl/tandem_msgs.idl with the vendor's own generator, linked to the vendor's library and to
# nothing of tandem. They prove that any DDS application can inject tracks into a run.
if(TANDEM_WITH_CYCLONEDDS)
  find_package(CycloneDDS 0.10 REQUIRED)
  idlc_generate(TARGET tandem_external_client_idl FILES ${TANDEM_IDL} WARNINGS no-implicit-extensibility)
  add_executable(cyclone_obstacle_client cyclone_obstacle_client.c)
  target_link_libraries(cyclone_obstacle_client PRIVATE tandem_external_client_idl CycloneDDS::ddsc)
endif()
