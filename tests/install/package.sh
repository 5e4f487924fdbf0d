#!/usr/bin/env bash
# package.sh: the Debian package on this machine, installed, run across three hosts, removed.
#   1. cpack builds tandem_<version>_amd64.deb from the build tree into a temporary directory;
#      its Depends must name the DDS libraries (computed by dpkg-shlibdeps) and nodejs.
#   2. `apt-get install ./tandem_*.deb` installs it and nothing else (every dependency is
#      already on this machine, so apt fetches nothing but the local file; its --no-download
#      refuses a local .deb); dpkg must list it installed, apt-get check must be content.
#      Refused, with the reason, when a tandem package is installed already.
#   3. /usr/bin/tandem --version and the in-process reference run (5 s figure-eight, --dds
#      local, the installed scenario and default deployment) run with the source and build
#      trees hidden under empty mounts, as on a machine without the checkout.
#   4. The installed binary runs /usr/share/tandem/deploy/three-hosts.json on three
#      network-namespace hosts (tests/integration/three_hosts.sh digest): every component's
#      per-step digests equal the reference's.
#   5. dpkg -r: every path the package brought (dpkg -L, less the directories that existed
#      before) is gone, /usr/share/tandem with them.
# The package and the namespaces are removed on every exit, failure and signal included.
# Exit 77 (skipped, with the reason) where packages cannot be installed or namespaces made.
source "$(dirname "${BASH_SOURCE[0]}")/../integration/lib.sh"
source "$(dirname "${BASH_SOURCE[0]}")/../integration/netns_hosts.sh"
BUILD="${TANDEM_BINARY_DIR:?set by ctest}"
CPACK="${CPACK_COMMAND:?set by ctest}"
read -r -a vendors <<<"${TANDEM_VENDORS:?set by ctest: the compiled-in DDS vendors}"
vendor="${vendors[0]}"
duration=5
ms_since() { echo $((($(date +%s%N) - $1) / 1000000)); }

[ "$(id -u)" -eq 0 ] || { echo "SKIP: installing a package needs root"; exit 77; }
netns_hosts_require
if dpkg-query -W -f='${Status}' tandem 2>/dev/null | grep -q "installed"; then
  fail "a tandem package is already installed ($(dpkg-query -W -f='${Version}' tandem)): this test installs and removes" \
    "its own; remove that one first (dpkg -r tandem)"
fi

# 1. The package.
start_ns=$(date +%s%N)
(cd "$BUILD" && "$CPACK" -G DEB -B "$WORK/pkg" >"$WORK/cpack.log" 2>&1) || { tail -30 "$WORK/cpack.log"; fail "cpack failed"; }
cpack_ms=$(ms_since "$start_ns")
debs=("$WORK"/pkg/tandem_*_amd64.deb)
[ "${#debs[@]}" = 1 ] && [ -f "${debs[0]}" ] || fail "cpack wrote no single tandem_*_amd64.deb in $WORK/pkg: ${debs[*]}"
deb="${debs[0]}"
depends=$(dpkg-deb -f "$deb" Depends)
echo "package: $(basename "$deb"), $(stat -c %s "$deb") bytes, cpack ${cpack_ms} ms"
echo "Depends: $depends"
echo "Recommends: $(dpkg-deb -f "$deb" Recommends)"
for dep in libfastrtps libddsc nodejs openssl; do
  [[ "$depends" == *"$dep"* ]] || fail "Depends names no $dep"
done
dpkg-deb --fsys-tarfile "$deb" | tar -t | sed 's|^\./|/|; s|/$||' | grep -v '^$' | sort -u >"$WORK/deb-paths.txt"
# The program, its data, documentation and manual page, and find_package(tandem)'s headers,
# archives and package files.
outside=$(grep -Ev '^/usr(/bin(/tandem)?|/share(/tandem(/.*)?|/doc(/tandem(/.*)?)?|/man(/man1(/tandem\.1\.gz)?)?)?|/include(/tandem(/.*)?)?|/lib(/libtandem_[a-z_]+\.a|/cmake(/tandem(/.*)?)?)?)?$' \
  "$WORK/deb-paths.txt" || true)
[ -z "$outside" ] || fail "the package holds paths outside /usr/bin/tandem, /usr/share/tandem, /usr/share/doc/tandem," \
  "/usr/share/man/man1/tandem.1.gz, /usr/include/tandem, /usr/lib/libtandem_*.a and /usr/lib/cmake/tandem: $outside"
grep -qx /usr/lib/cmake/tandem/tandemConfig.cmake "$WORK/deb-paths.txt" || fail "the package holds no tandemConfig.cmake"
while read -r p; do
  if [ -e "$p" ]; then echo "$p"; fi
done <"$WORK/deb-paths.txt" >"$WORK/existing-before.txt"
if grep -Eq '^/usr/(bin/tandem|share/tandem)$' "$WORK/existing-before.txt"; then
  fail "/usr/bin/tandem or /usr/share/tandem exists without a tandem package; remove it first"
fi

# 2. Install; removed again on every exit from here on.
installed=false
remove_package() {
  $installed || return 0
  dpkg -r tandem >"$WORK/remove.log" 2>&1 || cat "$WORK/remove.log"
  installed=false
}
add_cleanup remove_package
start_ns=$(date +%s%N)
installed=true
DEBIAN_FRONTEND=noninteractive apt-get install -y "$deb" >"$WORK/apt.log" 2>&1 ||
  { cat "$WORK/apt.log"; fail "apt-get install $deb failed"; }
install_ms=$(ms_since "$start_ns")
# The one package apt "gets" is the local file; anything else came from a registry.
if grep '^Get:' "$WORK/apt.log" | grep -vqF " $deb "; then
  cat "$WORK/apt.log"
  fail "apt-get fetched packages: every dependency should be on this machine already"
fi
grep -q '^0 upgraded, 1 newly installed, 0 to remove' "$WORK/apt.log" || { cat "$WORK/apt.log"; fail "apt-get installed more than tandem"; }
dpkg-query -W -f='${Status}' tandem | grep -q "^install ok installed$" || fail "dpkg does not list tandem installed"
apt-get check >"$WORK/check.log" 2>&1 || { cat "$WORK/check.log"; fail "apt-get check is not content after the install"; }
dpkg -L tandem | grep -vx '/\.' | sort -u >"$WORK/dpkg-L.txt"
cmp -s "$WORK/dpkg-L.txt" "$WORK/deb-paths.txt" || fail "dpkg -L tandem differs from the package's contents:" \
  "$(diff "$WORK/deb-paths.txt" "$WORK/dpkg-L.txt" | head -5)"
grep -qx /usr/bin/tandem "$WORK/dpkg-L.txt" || fail "dpkg -L tandem lists no /usr/bin/tandem"
grep -qx /usr/share/tandem/deploy/three-hosts.json "$WORK/dpkg-L.txt" || fail "dpkg -L tandem lists no three-hosts.json"
echo "apt-get install: ${install_ms} ms, $(wc -l <"$WORK/dpkg-L.txt") paths (dpkg -L tandem)"

# 3. The installed program without the checkout: --version and the in-process reference.
cwd="$WORK/cwd"
mkdir -p "$cwd"
source "$(dirname "${BASH_SOURCE[0]}")/hide_checkout.sh"
start_ns=$(date +%s%N)
isolated /usr/bin/tandem --version >"$WORK/version.txt" 2>&1 || { cat "$WORK/version.txt"; fail "/usr/bin/tandem --version failed"; }
first_run_ms=$(ms_since "$start_ns")
cat "$WORK/version.txt"
grep -q "^tandem [0-9][0-9.]* (commit [^)]*)$" "$WORK/version.txt" || fail "--version names no version and commit"
scenario=/usr/share/tandem/scenarios/figure-eight.json
start_ns=$(date +%s%N)
isolated /usr/bin/tandem run --scenario "$scenario" --dds local --duration-s "$duration" --runs-dir "$WORK/ref" --name run \
  --no-progress >"$WORK/ref.log" 2>&1 || { tail -20 "$WORK/ref.log"; fail "the installed tandem's in-process run failed"; }
ref_ms=$(ms_since "$start_ns")
[ -d "$WORK/ref/run/digests" ] || fail "the in-process run wrote no digests"
echo "first run after the install: --version ${first_run_ms} ms; in-process ${duration} s figure-eight ${ref_ms} ms"

# 4. Three hosts from the installed files. The harness runs in the background so that a signal
# reaches this shell at once; its own exit hook removes its namespaces.
hosts_pid=""
stop_hosts() {
  [ -n "$hosts_pid" ] || return 0
  kill -TERM "$hosts_pid" 2>/dev/null || true
  wait "$hosts_pid" 2>/dev/null || true
}
add_cleanup stop_hosts
TANDEM=/usr/bin/tandem DURATION="$duration" THREE_HOSTS_DEPLOY=/usr/share/tandem/deploy/three-hosts.json \
  THREE_HOSTS_SCENARIO="$scenario" THREE_HOSTS_REFERENCE="$WORK/ref/run" \
  "$SRC/tests/integration/three_hosts.sh" digest "$vendor" "$vendor" "$vendor" &
hosts_pid=$!
rc=0
wait "$hosts_pid" || rc=$?
hosts_pid=""
[ "$rc" = 0 ] || fail "the three-host run of the installed package failed (exit $rc)"

# 5. Remove: nothing of the package is left.
dpkg -r tandem >"$WORK/remove.log" 2>&1 || { cat "$WORK/remove.log"; fail "dpkg -r tandem failed"; }
installed=false
dpkg-query -W -f='${Status}' tandem 2>/dev/null | grep -q "ok installed" && fail "dpkg still lists tandem installed"
left=()
while read -r p; do
  grep -qxF "$p" "$WORK/existing-before.txt" && continue
  if [ -e "$p" ] || [ -L "$p" ]; then left+=("$p"); fi
done <"$WORK/dpkg-L.txt"
[ "${#left[@]}" = 0 ] || fail "dpkg -r left ${#left[@]} paths behind, e.g. ${left[*]:0:5}"
[ ! -e /usr/share/tandem ] || fail "/usr/share/tandem is still there after dpkg -r"
[ ! -e /usr/bin/tandem ] || fail "/usr/bin/tandem is still there after dpkg -r"
echo "dpkg -r: all $(wc -l <"$WORK/dpkg-L.txt") paths of dpkg -L gone (less the $(wc -l <"$WORK/existing-before.txt") shared directories)"
echo "PASS"
