#!/usr/bin/env bash
# Runs the soak set (ctest -L soak) N times in a configured build tree and prints each test's
# pass rate, its mean wall time and the load average the runs saw (docs/known-limitations.md
# quotes its table).
#
#   tests/stress/soak.sh [--runs N] [--build-dir DIR] [--regex R]
#     --runs N       repetitions of the whole set (default 3)
#     --build-dir    default: <repo>/build
#     --regex R      only the soak tests matching R (ctest -R)
set -euo pipefail
src=$(cd "$(dirname "$0")/../.." && pwd)
runs=3
build="$src/build"
regex=""
while (($#)); do
  case "$1" in
    --runs) runs=$2; shift 2 ;;
    --build-dir) build=$2; shift 2 ;;
    --regex) regex=$2; shift 2 ;;
    *) echo "soak.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
sel=(-L soak)
[ -n "$regex" ] && sel+=(-R "$regex")
out=$(mktemp -d /tmp/tandem-soak.XXXXXX)
trap 'rm -rf "$out"' EXIT
cd "$build"
mapfile -t tests < <(ctest "${sel[@]}" -N | sed -n 's/^ *Test *#[0-9]*: //p')
((${#tests[@]})) || { echo "soak.sh: no soak tests in $build" >&2; exit 1; }
echo "soak: ${#tests[@]} tests x $runs runs in $build"
loads=()
for ((i = 1; i <= runs; i++)); do
  loads+=("$(cut -d' ' -f1 /proc/loadavg)")
  ctest "${sel[@]}" --output-on-failure >"$out/run$i.log" 2>&1 || true
  loads+=("$(cut -d' ' -f1 /proc/loadavg)")
  echo "run $i/$runs done ($(grep -c ' Passed ' "$out/run$i.log" || true) passed)"
done
printf '\n| test | runs | passes | pass rate | mean wall s |\n|---|---|---|---|---|\n'
for t in "${tests[@]}"; do
  passes=0 total_s=0 n=0
  for ((i = 1; i <= runs; i++)); do
    line=$(grep -E "Test +#[0-9]+: $t \.+" "$out/run$i.log" | tail -1 || true)
    [ -n "$line" ] || continue
    n=$((n + 1))
    [[ "$line" == *" Passed "* ]] && passes=$((passes + 1))
    s=$(sed -n 's/.* \([0-9.]*\) sec$/\1/p' <<<"$line")
    total_s=$(awk -v a="$total_s" -v b="${s:-0}" 'BEGIN{print a+b}')
  done
  mean=$(awk -v a="$total_s" -v n="$n" 'BEGIN{ if (n) printf "%.1f", a/n; else print "-" }')
  rate=$(awk -v p="$passes" -v n="$n" 'BEGIN{ if (n) printf "%d%%", 100*p/n; else print "-" }')
  printf '| %s | %d | %d | %s | %s |\n' "$t" "$n" "$passes" "$rate" "$mean"
done
echo
echo "load average (1 min) before/after each run: ${loads[*]}; $(nproc) cores"
