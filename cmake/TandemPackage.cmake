# The Debian package of the install rules (cmake/TandemInstall.cmake): `cpack -G DEB` in a
# build tree (deploy/package.sh) writes tandem_<version>_amd64.deb, installed under /usr:
# /usr/bin/tandem and /usr/share/tandem, from which the installed tandem reads its data.
#
# Depends: the shared libraries tandem links (Fast DDS, Cyclone DDS, zstd, lz4, OpenSSL,
# tinyxml2, the C++ runtime; iceoryx comes with Cyclone's own Depends; xxhash is inlined) are
# computed by dpkg-shlibdeps from the binary; the programs tandem runs, which no library
# dependency shows, are named here:
#   nodejs   `tandem report` runs the report program with node (share/tandem/report, Node >= 18
#            as components/report/package.json's "engines" says)
#   openssl  `tandem security init` makes the PKI with the openssl command
# Recommends: chromium, which `tandem report` uses only for the PNG figures (--no-png skips it).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME tandem)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "tandem")
# The Maintainer field: a lab that publishes the package names itself here.
set(TANDEM_PACKAGE_MAINTAINER "tandem maintainers <tandem@localhost>" CACHE STRING
    "the Maintainer of the Debian package (name <email>)")
set(CPACK_PACKAGE_CONTACT "${TANDEM_PACKAGE_MAINTAINER}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "two helicopters carrying a cable-suspended payload, run as DDS components")
# The extended description, one line of the package's per line here (Debian Policy: under 80
# characters); CPack puts the summary above it.
string(JOIN "\n" CPACK_DEBIAN_PACKAGE_DESCRIPTION
  "tandem simulates two helicopters that carry one payload on cables. Each part"
  "(helicopters, cable, controller, mission, obstacles, wind, monitor) is a"
  "component exchanging DDS topics over Fast DDS or Cyclone DDS, in one process,"
  "one process per component or across machines. The package holds the tandem"
  "program and its data: the topic table and IDL, the QoS profiles, the shipped"
  "scenarios and deployments, and the report program.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_PACKAGE_FILE_NAME "${CPACK_PACKAGE_NAME}_${CPACK_PACKAGE_VERSION}_amd64")

set(CPACK_DEBIAN_PACKAGE_NAME tandem)
set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE amd64)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "nodejs (>= 18), openssl")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "chromium")
# The binary is built with the tree's Release flags; stripping it keeps the package small.
set(CPACK_STRIP_FILES ON)

include(CPack)
