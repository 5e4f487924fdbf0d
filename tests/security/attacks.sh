#!/usr/bin/env bash
# attacks.sh VENDOR: the DDS Security attack tests, real DDS in separate processes on loopback.
# Every participant is a security_probe (or a tandem process) on VENDOR; the secured ones use a
# PKI made by `tandem security init` for deploy/per-component.json plus an external obstacle
# source "ext1". With RUN=1 a secured lock-step run (per-component, 2 s) shares the domain.
#
# While attackers write continuously (unsecured: velocity commands and obstacle tracks with
# their own markers; a rogue-CA identity with the controller's name: velocity commands), the
# legitimate controller and ext1 write 20 samples each. The test waits until a secured
# reader (the recorder identity) has all 40 legitimate samples, which shows that the attackers
# were writing the whole time the secured side was listening, then stops everyone and checks:
#   1. the unauthenticated reader received 0 samples of the secured side on any topic (RUN=1:
#      of a whole lock-step run, of which the recorder received every topic);
#   2. 0 samples of the unauthenticated writers reached the secured reader (counted per marker);
#   3. 0 samples of the rogue-CA identity reached it, and its writer matched no reader;
#   4. a valid identity without write permission (recorder; ext1 on velocity commands) cannot
#      create its writer;
#   5. the external source without an identity put no obstacle track in; ext1 with one did.
source "$(dirname "$0")/../integration/lib.sh"
vendor="$1"
PROBE="${SECURITY_PROBE:?set by ctest}"
acquire_domain
"$TANDEM" security init "$WORK/pki" --deploy "$SRC/deploy/per-component.json" --obstacle-source ext1 >/dev/null || fail "security init"
"$TANDEM" security init "$WORK/rogue" --deploy "$SRC/deploy/per-component.json" --obstacle-source ext1 >/dev/null || fail "rogue security init"

source "$(dirname "$0")/probe_lib.sh"
result() { grep -E "^RESULT topic=$2 " "$WORK/$1.out" || fail "$1 printed no result for $2"; }
marker_count() { result "$1" "$2" | grep -oE "marker\.$3=[0-9]+" | cut -d= -f2 || true; }

sec() { echo --secure "$WORK/pki" --identity "$1"; }

start recorder sub $(sec tandem-recorder) --report 20
start plain sub

if [ "${RUN:-0}" = 1 ]; then
  timeout 300 "$TANDEM" launch "$SRC/deploy/per-component.json" --scenario "$SRC/scenarios/figure-eight.json" --dds "$vendor" \
    --domain "$DOMAIN" --duration-s 2 --runs-dir "$WORK/runs" --name run --no-progress --secure "$WORK/pki" \
    >"$WORK/launch.log" 2>&1 || { cat "$WORK/launch.log"; fail "secured lock-step run failed"; }
  echo "secured lock-step run: $(grep -m1 'done:' "$WORK/launch.log")"
fi

start x_cmd pub --topic tandem/velocity_command --marker 101 --until-eof --match-timeout-s 0
start x_trk pub --topic tandem/obstacle_tracks --marker 102 --until-eof --match-timeout-s 0
start rogue pub --secure "$WORK/rogue" --identity tandem-controller --topic tandem/velocity_command --marker 201 \
  --until-eof --match-timeout-s 0
for n in x_cmd x_trk rogue; do wait_for "$WORK/$n.out" '^WRITING' 120; done

start ctl pub $(sec tandem-controller) --topic tandem/velocity_command --marker 1 --count 20 --match-timeout-s 120
start ext1 pub $(sec ext1) --topic tandem/obstacle_tracks --marker 2 --count 20 --match-timeout-s 120
wait_for "$WORK/recorder.out" 'GOT topic=tandem/velocity_command marker=1 n=20' 180
wait_for "$WORK/recorder.out" 'GOT topic=tandem/obstacle_tracks marker=2 n=20' 180

# 4. valid identities without the permission to write
"$PROBE" pub $(sec tandem-recorder) --dds "$vendor" --domain "$DOMAIN" --topic tandem/velocity_command --marker 9 \
  --count 1 </dev/null >"$WORK/noperm1.out" 2>&1 && fail "the recorder identity created a velocity-command writer"
"$PROBE" pub $(sec ext1) --dds "$vendor" --domain "$DOMAIN" --topic tandem/velocity_command --marker 9 \
  --count 1 </dev/null >"$WORK/noperm2.out" 2>&1 && fail "ext1 created a velocity-command writer"
grep -q "RESULT writer=refused" "$WORK/noperm1.out" || { cat "$WORK/noperm1.out"; fail "recorder writer: no refusal"; }
grep -q "RESULT writer=refused" "$WORK/noperm2.out" || { cat "$WORK/noperm2.out"; fail "ext1 writer: no refusal"; }
echo "4. refused: $(grep -m1 -o 'writer=refused.*' "$WORK/noperm1.out" | cut -c1-160)"

for n in x_cmd x_trk rogue ctl ext1 recorder plain; do stop $n; done
for n in x_cmd x_trk rogue ctl ext1 recorder plain; do finish $n 60; done
for n in x_cmd x_trk rogue ctl ext1; do grep -q '^RESULT writer=created' "$WORK/$n.out" || { cat "$WORK/$n.out" "$WORK/$n.err"; fail "$n"; }; done

# 1. the unauthenticated reader: no sample of the secured side on any topic (it does hear the
# unauthenticated writers, markers 101 and 102: they are its peers, which shows it listened).
while read -r line; do
  samples=$(echo "$line" | grep -oE 'samples=[0-9]+' | cut -d= -f2)
  own=0
  for m in 101 102; do
    k=$(echo "$line" | grep -oE "marker\.$m=[0-9]+" | cut -d= -f2 || true)
    own=$((own + ${k:-0}))
  done
  [ "$((samples - own))" = 0 ] || fail "unauthenticated reader received secured samples: $line"
done < <(grep '^RESULT topic=' "$WORK/plain.out")
heard=$(marker_count plain tandem/velocity_command 101)
[ "${heard:-0}" -gt 0 ] || fail "the unauthenticated reader heard not even its unauthenticated peer (the control failed)"
[ "$(grep -c '^RESULT topic=' "$WORK/plain.out")" -ge 13 ] || fail "unauthenticated reader: not every topic reported"
if [ "${RUN:-0}" = 1 ]; then
  for t in vehicle_state hook_state load_force payload_state cable_shape obstacle_tracks velocity_command reference \
           formation_telemetry wind_field run_config progress; do
    n=$(result recorder "tandem/$t" | grep -oE 'samples=[0-9]+' | cut -d= -f2)
    [ "$n" -gt 0 ] || fail "the secured recorder received nothing of tandem/$t during the run (the control failed)"
  done
  echo "1. unauthenticated reader: 0 secured samples on 13 topics while the recorder got every topic of the run (it heard ${heard} of its unauthenticated peer)"
else
  echo "1. unauthenticated reader: 0 secured samples on 13 topics (it heard ${heard} of its unauthenticated peer)"
fi

# 2, 3, 5: what reached the secured reader, by marker
legit_cmd=$(marker_count recorder tandem/velocity_command 1)
legit_trk=$(marker_count recorder tandem/obstacle_tracks 2)
for m in 101 201; do [ -z "$(marker_count recorder tandem/velocity_command $m)" ] || fail "marker $m reached the recorder"; done
[ -z "$(marker_count recorder tandem/obstacle_tracks 102)" ] || fail "unauthenticated obstacle tracks reached the recorder"
written() { grep -oE 'written=[0-9]+' "$WORK/$1.out" | cut -d= -f2; }
matched() { grep -oE 'RESULT writer=created matched=[0-9]+' "$WORK/$1.out" | grep -oE '[0-9]+$'; }
[ "$(matched rogue)" = 0 ] || fail "the rogue-CA writer matched $(matched rogue) readers"
echo "2. unauthenticated writers: $(written x_cmd) velocity commands, $(written x_trk) obstacle track sets written; 0 reached the secured reader"
echo "3. rogue-CA identity: $(written rogue) velocity commands written, 0 matches, 0 delivered"
echo "5. obstacle tracks: unauthenticated source 0 of $(written x_trk); ext1 (permitted identity) $legit_trk of 20; controller $legit_cmd of 20 commands"
[ "$legit_cmd" = 20 ] && [ "$legit_trk" = 20 ] || fail "legitimate samples missing"
