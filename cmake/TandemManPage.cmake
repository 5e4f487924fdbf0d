# Writes TANDEM_MAN_OUT.gz, the manual page tandem(1), from `TANDEM_EXE --help` (run at install
# time by cmake/TandemPackage.cmake's install rule, which sets TANDEM_EXE, TANDEM_MAN_OUT,
# TANDEM_MAN_DATE, TANDEM_MAN_VERSION and TANDEM_MAN_SUMMARY). The help text goes verbatim into a
# no-fill block: backslashes escaped, a leading '.' or "'" guarded. Compressed with gzip -9n (no
# name, no timestamp), as Debian Policy asks.
execute_process(COMMAND "${TANDEM_EXE}" --help OUTPUT_VARIABLE help RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${TANDEM_EXE} --help failed (rc ${rc}): the manual page is made from it")
endif()
string(REPLACE "${TANDEM_EXE}" "tandem" help "${help}")
string(REPLACE "\\" "\\e" help "${help}")
string(REGEX REPLACE "(^|\n)([.'])" "\\1\\\\&\\2" help "${help}")
string(REPLACE "-" "\\-" summary "${TANDEM_MAN_SUMMARY}")
file(WRITE "${TANDEM_MAN_OUT}"
  ".TH TANDEM 1 \"${TANDEM_MAN_DATE}\" \"tandem ${TANDEM_MAN_VERSION}\" \"User Commands\"\n"
  ".SH NAME\ntandem \\- ${summary}\n"
  ".SH DESCRIPTION\n.nf\n${help}.fi\n"
  ".SH SEE ALSO\n\\fBtandem\\fR \\fISUBCOMMAND\\fR \\-\\-help; /usr/share/doc/tandem; /usr/share/tandem\n")
execute_process(COMMAND gzip -9n -f "${TANDEM_MAN_OUT}" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "gzip -9n ${TANDEM_MAN_OUT} failed")
endif()
