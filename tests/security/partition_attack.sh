#!/usr/bin/env bash
# partition_attack.sh VENDOR: helicopter 1 may write only its own vehicle state. Real DDS, each
# participant a security_probe process on VENDOR, with a PKI made by `tandem security init` for
# deploy/per-component.json. tandem/vehicle_state is partitioned by key (idl/topics.json): a
# helicopter writes in "vehicle-<id>", and its permissions let it publish nowhere else.
#
# A secured reader (the recorder identity, reading the topic's partitions "" and "vehicle-*" as
# tandem's readers do) listens while
#   - heli1 and heli2, with their own identities, write 20 states each in their own partitions
#     (the control: both partitions are open to their owners);
#   - heli1's identity tries to write vehicle 2's state: in "vehicle-2", in the default partition,
#     in the pattern "vehicle-*" and in both partitions at once; an unauthenticated participant
#     writes it in "vehicle-2".
# Each attacker either cannot create its writer (the vendor's access control refuses it) or its
# samples must reach the secured reader 0 times; both are counted and printed.
source "$(dirname "$0")/../integration/lib.sh"
vendor="$1"
PROBE="${SECURITY_PROBE:?set by ctest}"
acquire_domain
set -f  # the pattern partition "vehicle-*" below is an argument, not a glob
"$TANDEM" security init "$WORK/pki" --deploy "$SRC/deploy/per-component.json" >/dev/null || fail "security init"
grep -q '<partition>vehicle-1</partition>' "$WORK/pki/tandem-heli1.lower.permissions.xml" ||
  fail "heli1's permissions name no partition vehicle-1"

source "$(dirname "$0")/probe_lib.sh"
sec() { echo --secure "$WORK/pki" --identity "$1"; }
T=tandem/vehicle_state
delivered() {  # delivered MARKER: samples of that marker the secured reader got
  grep -E "^RESULT topic=$T " "$WORK/reader.out" | grep -oE "marker\.$1=[0-9]+" | cut -d= -f2 || true
}

start reader sub $(sec tandem-recorder) --topics $T --report 20

# The attackers: name, marker, arguments. Each writes vehicle 2's state until stopped, if it may.
attacks=(
  "heli1_in_vehicle2 11 $(sec tandem-heli1) --key 2 --partition vehicle-2"
  "heli1_in_default 12 $(sec tandem-heli1) --key 2"
  "heli1_in_pattern 13 $(sec tandem-heli1) --key 2 --partition vehicle-*"
  "heli1_in_both 14 $(sec tandem-heli1) --key 2 --partition vehicle-1 --partition vehicle-2"
  "unauthenticated_in_vehicle2 15 --key 2 --partition vehicle-2"
)
for a in "${attacks[@]}"; do
  read -r name marker args <<<"$a"
  # shellcheck disable=SC2086
  start "$name" pub --topic $T --marker "$marker" --until-eof --match-timeout-s 0 $args
done
for a in "${attacks[@]}"; do
  read -r name _ <<<"$a"
  wait_for "$WORK/$name.out" '^(WRITING|RESULT writer=refused)' 120
done

start heli1 pub $(sec tandem-heli1) --topic $T --key 1 --partition vehicle-1 --marker 1 --count 20 --match-timeout-s 120
start heli2 pub $(sec tandem-heli2) --topic $T --key 2 --partition vehicle-2 --marker 2 --count 20 --match-timeout-s 120
wait_for "$WORK/reader.out" "GOT topic=$T marker=1 n=20" 180
wait_for "$WORK/reader.out" "GOT topic=$T marker=2 n=20" 180

for n in heli1 heli2 reader; do stop "$n"; done
for a in "${attacks[@]}"; do
  read -r name _ <<<"$a"
  stop "$name"
done
for n in heli1 heli2 reader; do finish "$n" 60; done
for a in "${attacks[@]}"; do
  read -r name _ <<<"$a"
  finish "$name" 60
done

[ "$(delivered 1)" = 20 ] && [ "$(delivered 2)" = 20 ] ||
  fail "the owners' states did not all arrive: heli1 $(delivered 1) of 20, heli2 $(delivered 2) of 20"
echo "control: heli1 in vehicle-1 $(delivered 1) of 20, heli2 in vehicle-2 $(delivered 2) of 20 states delivered"
refused=0
for a in "${attacks[@]}"; do
  read -r name marker _ <<<"$a"
  got="$(delivered "$marker")"
  if grep -q '^RESULT writer=refused' "$WORK/$name.out"; then
    [ -z "$got" ] || fail "$name: refused, yet marker $marker arrived $got times"
    echo "$name: writer refused ($(grep -m1 -o 'writer=refused.*' "$WORK/$name.out" | cut -c16-150))"
    refused=$((refused + 1))
  else
    written=$(grep -oE 'written=[0-9]+' "$WORK/$name.out" | cut -d= -f2)
    [ -n "$written" ] || { cat "$WORK/$name.out" "$WORK/$name.err"; fail "$name printed no result"; }
    [ -z "$got" ] || fail "$name: $got of its $written states of vehicle 2 reached the secured reader"
    echo "$name: writer created, $written states of vehicle 2 written, 0 reached the secured reader"
  fi
done
# heli1's identity must be refused locally in every partition but its own (its permissions).
[ "$refused" -ge 4 ] || fail "only $refused of the 4 attacks with heli1's identity were refused at writer creation"
# The vendor's own log of a refusal goes to stderr: stdout holds the probe's lines alone.
for a in "${attacks[@]}"; do
  read -r name _ <<<"$a"
  bad=$(grep -cvE '^(WRITING|RESULT )' "$WORK/$name.out" || true)
  [ "$bad" = 0 ] || { cat "$WORK/$name.out"; fail "$name: $bad lines on stdout that are not the probe's (vendor log?)"; }
done
