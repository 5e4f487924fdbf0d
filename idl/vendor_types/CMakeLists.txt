# The IDL's types as each vendor's own generator makes them from idl/tandem_msgs.idl as it is
# (type names are then the wire names, "tandem::msg::ObstacleTrackSet"), compiled into one
# static library per vendor for outside applications that talk to a run through the vendor's
# API directly: tandem::types_fastdds (fastddsgen's classes and PubSubTypes) and
# tandem::types_cyclonedds (idlc's C structs and descriptors), installed and exported by
# cmake/TandemExport.cmake. tandem's own backends do not use them: the Fast DDS backend
# generates from a wrapped copy of the IDL and each backend keeps its generated code private.
# Both generators write a tandem_msgs.h, so each library's headers sit in a directory of their
# own (include/tandem/types/<vendor>/); one translation unit includes one vendor's.
if(TANDEM_WITH_FASTDDS)
  find_package(fastcdr REQUIRED)
  find_package(fastrtps 2.9 REQUIRED)
  set(types_fdds_dir ${CMAKE_CURRENT_BINARY_DIR}/fastdds)
  tandem_fastddsgen(${TANDEM_IDL} ${types_fdds_dir} types_fdds_outputs
                    "Running fastddsgen on idl/tandem_msgs.idl for tandem::types_fastdds")
  add_library(tandem_types_fastdds STATIC ${types_fdds_dir}/tandem_msgs.cxx ${types_fdds_dir}/tandem_msgsPubSubTypes.cxx)
  target_include_directories(tandem_types_fastdds PUBLIC $<BUILD_INTERFACE:${types_fdds_dir}>
                                                         $<INSTALL_INTERFACE:include/tandem/types/fastdds>)
  target_link_libraries(tandem_types_fastdds PUBLIC fastcdr fastrtps)
  set_target_properties(tandem_types_fastdds PROPERTIES EXPORT_NAME types_fastdds)
  set(TANDEM_TYPES_FASTDDS_HEADERS ${types_fdds_dir}/tandem_msgs.h ${types_fdds_dir}/tandem_msgsPubSubTypes.h
      CACHE INTERNAL "")
endif()
if(TANDEM_WITH_CYCLONEDDS)
  find_package(CycloneDDS 0.10 REQUIRED)
  # idlc writes tandem_msgs.{c,h} into this directory's build tree; the library compiles the .c.
  idlc_generate(TARGET tandem_types_cyclonedds_idl FILES ${TANDEM_IDL} WARNINGS no-implicit-extensibility)
  add_library(tandem_types_cyclonedds STATIC)
  target_link_libraries(tandem_types_cyclonedds PRIVATE $<BUILD_INTERFACE:tandem_types_cyclonedds_idl>
                                                PUBLIC CycloneDDS::ddsc)
  target_include_directories(tandem_types_cyclonedds PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>
                                                            $<INSTALL_INTERFACE:include/tandem/types/cyclonedds>)
  set_target_properties(tandem_types_cyclonedds PROPERTIES EXPORT_NAME types_cyclonedds LINKER_LANGUAGE C)
  set(TANDEM_TYPES_CYCLONEDDS_HEADERS ${CMAKE_CURRENT_BINARY_DIR}/tandem_msgs.h CACHE INTERNAL "")
endif()
