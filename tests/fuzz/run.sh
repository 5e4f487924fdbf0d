#!/usr/bin/env bash
# Builds the fuzz build (clang-14, libFuzzer + ASan + UBSan, its own directory) and runs every
# fuzz target: first each regression input of regressions/<target>/ once, then coverage-guided
# for N seconds from the seed corpus (the project's real files and the generated seeds) and the
# corpus earlier runs kept. Exits non-zero on any finding (crash, sanitizer report, leak,
# timeout, out-of-memory, or an oracle of the target); the input that found it is written to
# <build-dir>/findings/<target>/ — copy it to regressions/<target>/ when the defect is fixed.
#
#   tests/fuzz/run.sh [--seconds N] [--build-dir DIR] [--jobs J] [--only "t1 t2"]
#     --seconds N   fuzzing time per target (default 60; 0 = only the regressions and seeds)
#     --build-dir   default: <repo>/build-fuzz
#     --jobs J      build parallelism and targets fuzzed at once (default 2)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
src=$(cd "$here/../.." && pwd)
seconds=60
build="$src/build-fuzz"
jobs=2
only=""
while (($#)); do
  case "$1" in
    --seconds) seconds=$2; shift 2 ;;
    --build-dir) build=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --only) only=$2; shift 2 ;;
    *) echo "run.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
targets=(scenario deployment campaign qos_xml topics track_file track_fusion mcap xcdr1 pki)
[ -n "$only" ] && read -r -a targets <<<"$only"

t0=$(date +%s)
# shellcheck source=build_args.sh
. "$here/build_args.sh"
mkdir -p "$build"
# The tests are configured too (not built here): tests/stress/sanitize.sh address --fuzz-build
# builds and runs the core and component tiers in this directory.
cmake -S "$src" -B "$build" "${fuzz_cmake_args[@]}" >"$build/configure.log" 2>&1 || { cat "$build/configure.log"; exit 1; }
build_targets=(fuzz_seeds)
for t in "${targets[@]}"; do build_targets+=("fuzz_$t"); done
cmake --build "$build" -j"$jobs" --target "${build_targets[@]}" >"$build/build.log" 2>&1 || { tail -50 "$build/build.log"; exit 1; }
t1=$(date +%s)
echo "fuzz build: $((t1 - t0)) s ($build)"

# Seed corpora: the project's own files for the loaders, generated ones for the rest.
seeds="$build/seeds"
rm -rf "$seeds"
mkdir -p "$seeds"/{scenario,deployment,campaign,qos_xml,topics}
"$build/tests/fuzz/fuzz_seeds" "$seeds" >/dev/null
for f in "$src"/scenarios/*.json; do
  if grep -q '"measures"' "$f"; then cp "$f" "$seeds/campaign/"; else cp "$f" "$seeds/scenario/"; fi
done
cp "$src"/deploy/*.json "$src"/tests/security/*.json "$seeds/deployment/"
cp "$src"/qos/profiles.xml "$src"/qos/vendor/*.xml "$seeds/qos_xml/"
cp "$src"/idl/topics.json "$seeds/topics/"
# Dictionaries of the JSON and XML formats: every key and element name the real files use.
python3 - "$seeds" "$src" <<'PY'
import json, sys, glob, re, os
seeds, src = sys.argv[1], sys.argv[2]
def keys(v, out):
    if isinstance(v, dict):
        for k, x in v.items():
            out.add('"%s"' % k); keys(x, out)
    elif isinstance(v, list):
        for x in v: keys(x, out)
    elif isinstance(v, str) and len(v) < 40:
        out.add('"%s"' % v)
def write(name, words):
    with open(os.path.join(seeds, name + ".dict"), "w") as f:
        for i, w in enumerate(sorted(words)):
            f.write('k%d="%s"\n' % (i, w.replace("\\", "\\\\").replace('"', '\\"')))
for target, pattern in [("scenario", "scenario/*.json"), ("deployment", "deployment/*.json"),
                        ("campaign", "campaign/*.json"), ("topics", "topics/*.json")]:
    words = set()
    for p in glob.glob(os.path.join(seeds, pattern)):
        keys(json.load(open(p)), words)
    words |= {"{", "}", "[", "]", ":", ",", "null", "true", "false", "-1", "1e400", "4294967296"}
    write(target, words)
words = set()
for p in glob.glob(os.path.join(seeds, "qos_xml/*.xml")):
    text = open(p).read()
    words |= {"<%s>" % t for t in re.findall(r"<([A-Za-z_][\w.:-]*)", text)}
    words |= {"</%s>" % t for t in re.findall(r"<([A-Za-z_][\w.:-]*)", text)}
    words |= {'%s="' % a for a in re.findall(r'\s([A-Za-z_][\w:-]*)="', text)}
    words |= set(re.findall(r">([^<>\s]{1,30})<", text))
write("qos_xml", words)
PY
dict_of() {
  case "$1" in
    mcap|track_file|xcdr1) echo "$here/dict/$1.dict" ;;
    pki) echo "$here/dict/pem.dict" ;;
    track_fusion) echo "" ;;
    *) echo "$seeds/$1.dict" ;;
  esac
}

results="$build/results"
rm -rf "$results"
mkdir -p "$results"
run_one() {
  local t=$1 bin="$build/tests/fuzz/fuzz_$1" log="$results/$1.log" rc=0
  local corpus="$build/corpus/$t" findings="$build/findings/$t/"
  mkdir -p "$corpus" "$findings" "$seeds/$t"
  export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:abort_on_error=1:symbolize=1"
  export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
  local regress=("$here/regressions/$t"/*)
  if [ -e "${regress[0]}" ]; then
    "$bin" -runs=1 "${regress[@]}" >"$log.regressions" 2>&1 || { echo "regressions FAILED" >"$results/$t.status"; cp "$log.regressions" "$log"; return 0; }
  fi
  local dict
  dict=$(dict_of "$t")
  local args=(-max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1
              -artifact_prefix="$findings")
  [ -n "$dict" ] && args+=(-dict="$dict")
  [ "$seconds" = 0 ] && args=(-runs=0 -print_final_stats=1 -artifact_prefix="$findings")
  "$bin" "${args[@]}" "$corpus" "$seeds/$t" >"$log" 2>&1 || rc=$?
  if ((rc == 0)); then echo ok >"$results/$t.status"; else echo "FINDING (rc $rc)" >"$results/$t.status"; fi
}
running=0
for t in "${targets[@]}"; do
  run_one "$t" &
  running=$((running + 1))
  if ((running >= jobs)); then wait -n || true; running=$((running - 1)); fi
done
wait

failed=0
printf '%-14s %12s %8s %8s  %s\n' target executions exec/s corpus result
for t in "${targets[@]}"; do
  log="$results/$t.log"
  execs=$(awk '/stat::number_of_executed_units:/ {v = $2} END {print v}' "$log")
  rate=$(awk '/stat::average_exec_per_sec:/ {v = $2} END {print v}' "$log")
  corpus=$(find "$build/corpus/$t" -type f | wc -l)
  status=$(cat "$results/$t.status" 2>/dev/null || echo "no result")
  printf '%-14s %12s %8s %8s  %s\n' "$t" "${execs:-?}" "${rate:-?}" "$corpus" "$status"
  if [ "$status" != ok ]; then
    failed=1
    echo "---- $t: $log" >&2
    grep -E 'fuzz finding|ERROR: (AddressSanitizer|libFuzzer|LeakSanitizer)|runtime error|SUMMARY|Test unit written|^    #[0-9] ' "$log" | head -30 >&2 || tail -30 "$log" >&2
  fi
done
echo "fuzz: ${#targets[@]} targets x ${seconds} s, total $(($(date +%s) - t0)) s"
exit $failed
