#!/usr/bin/env bash
# Installs every build and test dependency of tandem from Debian 12's registry.
# Idempotent: packages already present are left alone. Needs root (or sudo).
set -euo pipefail

packages=(
  cmake g++ make pkg-config python3
  libeigen3-dev nlohmann-json3-dev libcli11-dev libtinyxml2-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libfastrtps-dev libfastcdr-dev fastddsgen
  liblz4-dev libzstd-dev
  cyclonedds-dev cyclonedds-tools
  libxxhash-dev
  libddsc0debian openssl libssl-dev   # DDS Security: Cyclone's libdds_security_* plugins; the test PKI
  iproute2 procps nftables
  nodejs chromium
  # Fuzzing and sanitizer builds (tests/fuzz/run.sh, docs/robustness.md): clang with libFuzzer
  # and the ASan/UBSan/TSan runtimes.
  clang-14 libclang-rt-14-dev
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

# Debian's npm is a package of its own; a Node.js build that ships npm (NodeSource) needs none.
command -v npm >/dev/null 2>&1 || missing+=(npm)

if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
