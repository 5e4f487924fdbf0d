#!/usr/bin/env bash
# replay_reproduce.sh COMPONENT RECORD_DDS REPLAY_DDS [OBSERVER_DDS]: bit-for-bit reproduction from a recording.
#   1. A lock-step run of figure-eight.json, one process per component on RECORD_DDS, recorded.
#   2. A fresh COMPONENT (controller or cable) alone, on REPLAY_DDS, with the recorded run id,
#      fed by `tandem replay --paced-by COMPONENT` with everything it consumes from the file
#      (its own outputs excluded): the recorded RunConfig, its input frames, the other members'
#      Progress. An external `tandem record` on OBSERVER_DDS (default REPLAY_DDS) records its outputs.
#   3. Its per-step digests must equal the recorded run's, every step; its outputs must be
#      byte-identical to the recorded ones (controller: every velocity command and telemetry
#      frame; cable: every frame the observer got, which is outside the roster and may miss some).
# CORRUPT_TOOL set (tests/recorder/corrupt_payloads): the file replayed is the recording with an
# undecodable copy inserted after every 7th message of each topic; the replay must leave out
# and count exactly those, per topic, and the digests and outputs must still be equal.
source "$(dirname "$0")/../integration/lib.sh"
comp="$1" rec_dds="$2" rep_dds="$3" obs_dds="${4:-$3}"
seconds=3
case "$comp" in
  controller) outputs="tandem/velocity_command,tandem/formation_telemetry" subset="" ;;
  cable) outputs="tandem/hook_state,tandem/load_force,tandem/payload_state,tandem/cable_shape" subset="--subset" ;;
  *) fail "unknown component $comp" ;;
esac
acquire_domain
"$TANDEM" launch "$SRC/deploy/per-component.json" --scenario "$SRC/scenarios/figure-eight.json" --dds "$rec_dds" \
  --domain "$DOMAIN" --duration-s "$seconds" --runs-dir "$WORK/runs" --name orig --no-progress --record >"$WORK/orig.txt" 2>&1 ||
  { cat "$WORK/orig.txt"; fail "recorded run failed"; }
orig="$WORK/runs/orig"
run_id=$("$TANDEM" info "$orig/run.mcap" | sed -n 's/^    run_id = //p' | head -1)
[ -n "$run_id" ] || fail "no run_id in the recording's metadata"
replayed="$orig/run.mcap"
if [ -n "${CORRUPT_TOOL:-}" ]; then
  replayed="$WORK/corrupted.mcap"
  "$CORRUPT_TOOL" "$orig/run.mcap" "$replayed" 7 insert >"$WORK/corrupted.txt" || fail "corrupt_payloads failed"
  # Expected: the corrupted copies of the topics the replay sends (not the excluded outputs).
  expected=$(awk -v ex=",$outputs," 'index(ex, "," $1 ",") == 0 && $3 > 0 { n += $3 } END { print n + 0 }' "$WORK/corrupted.txt")
  [ "$expected" -gt 0 ] || fail "nothing corrupted: $(cat "$WORK/corrupted.txt")"
fi
echo "recorded run $run_id on $rec_dds; replaying into a fresh $comp on $rep_dds, observed on $obs_dds"

"$TANDEM" record --dds "$obs_dds" --domain "$DOMAIN" --topics "$outputs" -o "$WORK/outputs.mcap" >"$WORK/rec.txt" 2>&1 &
recorder=$!
PIDS+=("$recorder")
"$TANDEM" run --deploy "$SRC/deploy/per-component.json" --process "$comp" --scenario "$SRC/scenarios/figure-eight.json" \
  --dds "$rep_dds" --domain "$DOMAIN" --duration-s "$seconds" --runs-dir "$WORK/runs" --name live --no-progress \
  --record --run-id "$run_id" >"$WORK/live.txt" 2>&1 &
live=$!
PIDS+=("$live")
sleep 1
"$TANDEM" replay "$replayed" --dds "$rep_dds" --domain "$DOMAIN" --asap --paced-by "$comp" --exclude-topics "$outputs" \
  >"$WORK/replay.txt" 2>&1 || { cat "$WORK/replay.txt" "$WORK/live.txt"; fail "replay failed"; }
cat "$WORK/replay.txt"
if [ -n "${CORRUPT_TOOL:-}" ]; then
  got=$(sed -n 's/.*: \([0-9]*\) undecodable samples not sent.*/\1/p' "$WORK/replay.txt")
  [ "$got" = "$expected" ] || fail "replay left out ${got:-no} undecodable samples, $expected were inserted"
  while read -r topic valid bad; do
    case ",$outputs," in *",$topic,"*) continue ;; esac
    [ "$bad" -gt 0 ] || continue
    grep -q "[(, ]$topic $bad[,)]" "$WORK/replay.txt" || fail "replay does not count $bad undecodable samples of $topic"
  done <"$WORK/corrupted.txt"
  echo "replay left out and counted the $expected undecodable samples"
fi
wait "$live" || { cat "$WORK/live.txt"; fail "the fresh $comp failed"; }
sleep 0.5
kill -INT "$recorder"
wait "$recorder" || { cat "$WORK/rec.txt"; fail "the observer recorder failed"; }
cat "$WORK/rec.txt"
a="$orig/digests/$comp.u64" b="$WORK/runs/live/digests/$comp.u64"
[ -s "$b" ] || fail "no digests of the fresh $comp"
[ "$(stat -c %s "$a")" = "$(stat -c %s "$b")" ] || fail "$comp: $(($(stat -c %s "$a") / 8)) recorded steps, $(($(stat -c %s "$b") / 8)) replayed"
cmp "$a" "$b" || fail "$comp: digests differ"
echo "digests equal: $comp, $(($(stat -c %s "$a") / 8)) steps"
node "$SRC/tests/mcap/compare.mjs" "$orig/run.mcap" "$WORK/outputs.mcap" --topics "$outputs" $subset || fail "outputs differ"
