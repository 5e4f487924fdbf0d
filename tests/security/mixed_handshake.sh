#!/usr/bin/env bash
# mixed_handshake.sh: secured, encrypted traffic between Fast DDS 2.9.1 and Cyclone DDS 0.10 in
# both directions, and the handshake-order workaround that it needs (dds-runtime.md B.4.3).
# Cyclone fails as replier to a handshake that Fast DDS starts; the side whose identity sorts
# lower starts. `tandem security init` therefore gives every identity a Cyclone (lower half) and
# a Fast DDS (upper half) certificate. Here a writer and a reader of velocity commands, one per
# vendor, with their vendor's own identities: 20 of 20 samples arrive in each direction. With
# the halves swapped (Fast DDS lower, so Fast starts), the writer never matches within 30 s.
source "$(dirname "$0")/../integration/lib.sh"
PROBE="${SECURITY_PROBE:?set by ctest}"
acquire_domain
"$TANDEM" security init "$WORK/pki" --deploy "$SRC/deploy/per-component.json" >/dev/null || fail "security init"

# pair NAME PUB_VENDOR SUB_VENDOR [PUB_HALF SUB_HALF]: writes RESULT lines into NAME.pub/.sub.
pair() {
  local name="$1" pv="$2" sv="$3" ph=() sh=()
  [ -n "${4:-}" ] && ph=(--half "$4") && sh=(--half "$5")
  mkfifo "$WORK/$name.in"
  "$PROBE" sub --dds "$sv" --domain "$DOMAIN" --secure "$WORK/pki" --identity tandem-recorder "${sh[@]}" \
    --topics tandem/velocity_command --report 20 <"$WORK/$name.in" >"$WORK/$name.sub" 2>&1 &
  PIDS+=($!)
  local sub=$!
  "$PROBE" pub --dds "$pv" --domain "$DOMAIN" --secure "$WORK/pki" --identity tandem-controller "${ph[@]}" \
    --topic tandem/velocity_command --marker 1 --count 20 --match-timeout-s 30 <"$WORK/$name.in" >"$WORK/$name.pub" 2>&1 &
  PIDS+=($!)
  local pub=$!
  exec {in}>"$WORK/$name.in"  # both probes have opened it for reading: now this does not block
  # Until the reader has all 20, or the writer has given up waiting for a match and written.
  local deadline=$((SECONDS + 120))
  until grep -qs "GOT topic" "$WORK/$name.sub" || { [ -n "${4:-}" ] && grep -qs WRITING "$WORK/$name.pub"; }; do
    [ $SECONDS -lt $deadline ] || { cat "$WORK/$name.pub" "$WORK/$name.sub"; fail "$name: timeout"; }
    sleep 0.1
  done
  exec {in}>&-
  wait $sub $pub || true
}
delivered() { grep -oE 'marker\.1=[0-9]+' "$WORK/$1.sub" | cut -d= -f2; }
writer_matched() { grep -oE 'RESULT writer=created matched=[0-9]+' "$WORK/$1.pub" | grep -oE '[0-9]+$'; }

pair fast_to_cyclone fastdds cyclonedds
pair cyclone_to_fast cyclonedds fastdds
pair swapped fastdds cyclonedds lower upper
for n in fast_to_cyclone cyclone_to_fast; do
  [ "$(delivered $n)" = 20 ] || { cat "$WORK/$n.pub" "$WORK/$n.sub"; fail "$n: $(delivered $n) of 20 delivered"; }
  echo "$n (encrypted, vendor halves): 20 of 20 delivered"
done
[ "$(writer_matched swapped)" = 0 ] || { cat "$WORK/swapped.pub" "$WORK/swapped.sub"; fail "swapped halves: the writer matched"; }
[ -z "$(delivered swapped)" ] || fail "swapped halves: samples were delivered"
echo "swapped halves (Fast DDS starts the handshake): no match within 30 s, 0 delivered"
