"""The Python side of tests/support/test_domain.cpp: the first free DDS test domain, held by an
exclusive lock on /tmp/tandem-test-domain-<id>.lock until the process exits (same ids, same files)."""
import fcntl
import sys

FIRST_DOMAIN = 10
DOMAIN_COUNT = 200


def acquire_domain(tool):
    """(domain id, lock file); the caller keeps the file open for as long as it uses the domain."""
    for d in range(FIRST_DOMAIN, FIRST_DOMAIN + DOMAIN_COUNT):
        f = open(f"/tmp/tandem-test-domain-{d}.lock", "w")
        try:
            fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
            return d, f
        except OSError:
            f.close()
    sys.exit(f"{tool}: no free test domain")
