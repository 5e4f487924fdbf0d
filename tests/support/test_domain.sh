# acquire_domain (sourced by shell tests and benchmarks): sets DOMAIN to the first free DDS
# domain id and holds its lock until this shell exits. The same lock files as test_domain.cpp
# and test_domain.py (/tmp/tandem-test-domain-<id>.lock, ids 10..209), so C++, Python and shell
# tests and benchmarks running at once never share a domain.
acquire_domain() {
  for d in $(seq 10 209); do
    exec {lockfd}>"/tmp/tandem-test-domain-$d.lock"
    if flock -n "$lockfd"; then
      DOMAIN=$d
      return 0
    fi
    exec {lockfd}>&-
  done
  echo "no free test domain" >&2
  exit 1
}
