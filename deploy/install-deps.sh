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
  gdb                         # the stacks of a hung run in the integration tests (tests/integration/lib.sh bounded)
  nodejs chromium
  # ROS 2's IDL toolchain (the ros2 tests check the generated tandem_msgs with ROS 2's own
  # msg2idl and rosidl parser; Debian 12 packages it, not ROS 2 itself)
  rosidl-tools python3-rosidl rosidl-cmake rosidl-generator-c-cpp
  # tandem view: the WebSocket server (Boost.Beast, header-only)
  libboost1.81-dev
  # Fuzzing and sanitizer builds (tests/fuzz/run.sh, docs/robustness.md): clang with libFuzzer
  # and the ASan/UBSan/TSan runtimes.
  clang-14 libclang-rt-14-dev
)
# tandem campaign --executor slurm and its test (tests/campaign/slurm_cluster.sh starts a
# single-node cluster of its own: munged, slurmctld, slurmd; the clients sbatch, squeue, scancel).
packages+=(slurmctld slurmd slurm-client munge)
# Cyclone DDS's iceoryx shared memory: iox-roudi, the daemon tandem launch runs for it
# (qos/vendor/cyclonedds.json; libddsc0debian already pulls the iceoryx libraries).
packages+=(iceoryx)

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
