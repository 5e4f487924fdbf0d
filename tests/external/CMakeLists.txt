# Independent external obstacle sources: small programs built from
# idl/tandem_msgs.idl with the vendor's own generator, linked to the vendor's library and to
# nothing of tandem. They prove that any DDS application can inject tracks into a run.
if(TANDEM_WITH_CYCLONEDDS)
  find_package(CycloneDDS 0.10 REQUIRED)
  idlc_generate(TARGET tandem_external_client_idl FILES ${TANDEM_IDL} WARNINGS no-implicit-extensibility)
  add_executable(cyclone_obstacle_client cyclone_obstacle_client.c)
  target_link_libraries(cyclone_obstacle_client PRIVATE tandem_external_client_idl CycloneDDS::ddsc)
endif()
if(TANDEM_WITH_FASTDDS)
  # The same from the Fast DDS side: fastddsgen on the IDL as it is (the type names are then the
  # IDL's own, as on the wire), linked to libfastrtps and libfastcdr only.
  find_package(fastcdr REQUIRED)
  find_package(fastrtps 2.9 REQUIRED)
  set(ext_fdds_dir ${CMAKE_CURRENT_BINARY_DIR}/fastddsgen)
  tandem_fastddsgen(${TANDEM_IDL} ${ext_fdds_dir} ext_fdds_outputs
                    "Running fastddsgen on idl/tandem_msgs.idl for the external Fast DDS client")
  add_executable(fastdds_obstacle_client fastdds_obstacle_client.cpp ${ext_fdds_dir}/tandem_msgs.cxx
                 ${ext_fdds_dir}/tandem_msgsPubSubTypes.cxx)
  target_include_directories(fastdds_obstacle_client PRIVATE ${ext_fdds_dir})
  target_link_libraries(fastdds_obstacle_client PRIVATE fastrtps fastcdr)
endif()
if(TANDEM_WITH_FASTDDS)
  # A raw writer of tandem's type names that sends garbage (robustness.md, "Garbage from a raw
  # DDS writer"): its own TopicDataType copies the bytes it is given; tandem's header-only XCDR1
  # codec only makes the valid samples the garbage is cut from.
  add_executable(fastdds_garbage_writer fastdds_garbage_writer.cpp)
  target_link_libraries(fastdds_garbage_writer PRIVATE fastrtps fastcdr tandem_transport_api)
endif()
