# The Debian package of the install rules (cmake/TandemInstall.cmake): `cpack -G DEB` in a
# build tree (deploy/package.sh) writes tandem_<version>_amd64.deb, installed under /usr:
# /usr/bin/tandem and /usr/share/tandem, from which the installed tandem reads its data, the
# files of find_package(tandem) (/usr/include/tandem, /usr/lib), /usr/share/doc/tandem and
# the manual page.
#
# Depends: the shared libraries tandem links (Fast DDS, Cyclone DDS, zstd, lz4, OpenSSL,
# tinyxml2, the C++ runtime; iceoryx comes with Cyclone's own Depends; xxhash is inlined) are
# computed by dpkg-shlibdeps from the binary; the programs tandem runs, which no library
# dependency shows, are named here:
#   nodejs   `tandem report` runs the report program with node (share/tandem/report, Node >= 18
#            as components/report/package.json's "engines" says)
#   openssl  `tandem security init` makes the PKI with the openssl command
# Recommends: chromium, which `tandem report` uses only for the PNG figures (--no-png skips it).
# Suggests: what an outside application needs to build against find_package(tandem).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME tandem)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "tandem")
# The Maintainer field (and the changelog's signature): a lab that publishes the package names
# itself with -DTANDEM_PACKAGE_MAINTAINER="Name <email>". The default is whoever builds it, as
# Debian's own tools take it: DEBFULLNAME and DEBEMAIL, else git's user.name and user.email,
# else a placeholder (lintian: bogus-mail-host).
set(tandem_default_maintainer "tandem developers <tandem@localhost>")
if(DEFINED ENV{DEBFULLNAME} AND DEFINED ENV{DEBEMAIL})
  set(tandem_default_maintainer "$ENV{DEBFULLNAME} <$ENV{DEBEMAIL}>")
else()
  find_package(Git QUIET)
  if(GIT_FOUND)
    execute_process(COMMAND ${GIT_EXECUTABLE} config user.name WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                    OUTPUT_VARIABLE tandem_git_name OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    execute_process(COMMAND ${GIT_EXECUTABLE} config user.email WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                    OUTPUT_VARIABLE tandem_git_email OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(tandem_git_name AND tandem_git_email)
      set(tandem_default_maintainer "${tandem_git_name} <${tandem_git_email}>")
    endif()
  endif()
endif()
set(TANDEM_PACKAGE_MAINTAINER "${tandem_default_maintainer}" CACHE STRING
    "the Maintainer of the Debian package (name <email>)")
if(NOT TANDEM_PACKAGE_MAINTAINER MATCHES "^[^<>]+ <[^<>@ ]+@[^<>@ ]+>$")
  message(FATAL_ERROR "TANDEM_PACKAGE_MAINTAINER is '${TANDEM_PACKAGE_MAINTAINER}': it must be 'Name <email>'")
endif()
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

# /usr/share/doc/tandem (also in a `cmake --install` prefix): the copyright file and the
# changelog. copyright is debian/copyright (tandem: no licence granted yet) followed by one
# paragraph per licence of the report program's npm packages, from its lock file. The version
# has no Debian revision (a native package), so the changelog is changelog.gz: one entry for
# this version and commit, dated by the commit, signed by the maintainer, compressed as Debian
# Policy asks (gzip -9n: no name, no timestamp).
set(tandem_doc_dir ${PROJECT_BINARY_DIR}/package-doc)
file(MAKE_DIRECTORY ${tandem_doc_dir})
file(READ ${PROJECT_SOURCE_DIR}/debian/copyright tandem_copyright)
file(READ ${PROJECT_SOURCE_DIR}/components/report/package-lock.json tandem_report_lock)
string(JSON tandem_lock_n LENGTH "${tandem_report_lock}" packages)
math(EXPR tandem_lock_last "${tandem_lock_n} - 1")
set(tandem_npm_licences "")
foreach(i RANGE ${tandem_lock_last})
  string(JSON key MEMBER "${tandem_report_lock}" packages ${i})
  if(NOT key MATCHES "^node_modules/")  # "" is the report program itself
    continue()
  endif()
  string(JSON licence ERROR_VARIABLE no_licence GET "${tandem_report_lock}" packages "${key}" license)
  if(no_licence)
    message(FATAL_ERROR "components/report/package-lock.json: $.packages[\"${key}\"].license is missing: debian/copyright needs it")
  endif()
  list(APPEND tandem_npm_licences ${licence})
  string(MAKE_C_IDENTIFIER "${licence}" id)
  list(APPEND tandem_npm_files_${id} "usr/share/tandem/report/${key}/*")
endforeach()
list(REMOVE_DUPLICATES tandem_npm_licences)
list(SORT tandem_npm_licences)
foreach(licence IN LISTS tandem_npm_licences)
  string(MAKE_C_IDENTIFIER "${licence}" id)
  list(JOIN tandem_npm_files_${id} "\n " files)
  string(APPEND tandem_copyright "\nFiles: ${files}\nCopyright: the authors each package names (its package.json and licence file)\n"
         "License: ${licence}\n The text of the licence is in each package's directory (LICENSE, LICENSE.md or\n"
         " LICENSE.txt), as its authors ship it.\n")
endforeach()
file(WRITE ${tandem_doc_dir}/copyright "${tandem_copyright}")
find_package(Git QUIET)
set(tandem_changelog_date "")
set(tandem_changelog_commit unknown)
if(GIT_FOUND AND EXISTS ${PROJECT_SOURCE_DIR}/.git)
  execute_process(COMMAND ${GIT_EXECUTABLE} log -1 --format=%cD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE tandem_changelog_date OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE tandem_changelog_commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  execute_process(COMMAND ${GIT_EXECUTABLE} log -1 --format=%cs WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE tandem_man_date OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
endif()
if(NOT tandem_man_date)
  string(TIMESTAMP tandem_man_date "%Y-%m-%d" UTC)
endif()
if(NOT tandem_changelog_date)
  execute_process(COMMAND date -R OUTPUT_VARIABLE tandem_changelog_date OUTPUT_STRIP_TRAILING_WHITESPACE)
endif()
file(WRITE ${tandem_doc_dir}/changelog
  "tandem (${PROJECT_VERSION}) unstable; urgency=medium\n\n"
  "  * tandem ${PROJECT_VERSION}, built from commit ${tandem_changelog_commit}.\n\n"
  " -- ${TANDEM_PACKAGE_MAINTAINER}  ${tandem_changelog_date}\n")
execute_process(COMMAND gzip -9n -c ${tandem_doc_dir}/changelog OUTPUT_FILE ${tandem_doc_dir}/changelog.gz
                RESULT_VARIABLE tandem_gzip_rc)
if(NOT tandem_gzip_rc EQUAL 0)
  message(FATAL_ERROR "gzip -9n of ${tandem_doc_dir}/changelog failed")
endif()
install(FILES ${tandem_doc_dir}/copyright ${tandem_doc_dir}/changelog.gz DESTINATION ${CMAKE_INSTALL_DOCDIR})
# The manual page tandem(1), made at install time from the program's own `--help` (the one
# description of its verbs and options) by cmake/TandemManPage.cmake.
install(CODE "
  set(TANDEM_EXE \"$<TARGET_FILE:tandem>\")
  set(TANDEM_MAN_OUT \"${tandem_doc_dir}/tandem.1\")
  set(TANDEM_MAN_DATE \"${tandem_man_date}\")
  set(TANDEM_MAN_VERSION \"${PROJECT_VERSION}\")
  set(TANDEM_MAN_SUMMARY \"${CPACK_PACKAGE_DESCRIPTION_SUMMARY}\")
  include(\"${CMAKE_CURRENT_LIST_DIR}/TandemManPage.cmake\")
  file(INSTALL \"${tandem_doc_dir}/tandem.1.gz\" DESTINATION \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_MANDIR}/man1\")")
set(CPACK_PACKAGE_FILE_NAME "${CPACK_PACKAGE_NAME}_${CPACK_PACKAGE_VERSION}_amd64")

set(CPACK_DEBIAN_PACKAGE_NAME tandem)
set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE amd64)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "nodejs (>= 18), openssl")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "chromium")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "cmake, g++, libfastrtps-dev, libfastcdr-dev, cyclonedds-dev, libtinyxml2-dev")
# The binary is built with the tree's Release flags; stripping it keeps the package small.
set(CPACK_STRIP_FILES ON)

include(CPack)
