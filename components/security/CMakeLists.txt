# The DDS Security PKI and its signed documents (openssl CLI to make them, libcrypto to check
# them). No DDS vendor, no topic table: the app decides the identities, the backends use the files.
find_package(OpenSSL REQUIRED)
find_package(tinyxml2 REQUIRED CONFIG)
add_library(tandem_security STATIC src/pki.cpp)
target_include_directories(tandem_security PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# check_identity returns the transport API's IdentityFiles (tandem/transport/security.hpp).
target_link_libraries(tandem_security
  PUBLIC tandem_transport_api
  PRIVATE OpenSSL::Crypto tinyxml2::tinyxml2 nlohmann_json::nlohmann_json)
