#!/usr/bin/env bash
# full_disk.sh TEST_BINARY: runs the full-disk test of the MCAP writer on a 512 KiB tmpfs,
# mounted in a private mount namespace (nothing is left mounted, also on failure). Where no
# such file system can be made (no root, no unshare), the test reports itself skipped.
set -uo pipefail
bin="$1"
dir="$(mktemp -d /tmp/tandem-rec-fulldisk.XXXXXX)"
trap 'rm -rf "$dir"' EXIT
if command -v unshare >/dev/null && unshare -m --propagation private true 2>/dev/null; then
  unshare -m --propagation private sh -c "
    if mount -t tmpfs -o size=512k tandem-rec-fulldisk '$dir'; then
      TANDEM_SMALL_FS='$dir' '$bin' --gtest_filter='*McapFullDisk.*'
    else
      echo 'full_disk.sh: cannot mount a tmpfs: the test skips'; '$bin' --gtest_filter='*McapFullDisk.*'
    fi"
  exit $?
fi
echo "full_disk.sh: cannot make a private mount namespace (unshare -m): the test skips"
"$bin" --gtest_filter='*McapFullDisk.*'
