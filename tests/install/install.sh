#!/usr/bin/env bash
# install.sh: `cmake --install` into a temporary prefix, then the installed tandem on its own:
# with the source and build trees hidden (an empty tmpfs mounted over each, in a private mount
# namespace per command) and from a directory outside both, it prints its version, runs a 5 s
# figure-eight lock-step on each vendor with the default deployment from its data directory,
# recorded; `tandem info` reads each recording and `tandem report` renders it. Any file the
# installed program still took from the checkout is missing there, so the step that needs it
# fails. The two vendors' per-step digests must be equal (a lock-step run is deterministic).
source "$(dirname "${BASH_SOURCE[0]}")/../integration/lib.sh"
BUILD="${TANDEM_BINARY_DIR:?set by ctest}"
CMAKE="${CMAKE_COMMAND:?set by ctest}"
read -r -a vendors <<<"${TANDEM_VENDORS:?set by ctest: the compiled-in DDS vendors}"
prefix="$WORK/prefix"  # removed with $WORK at exit, on failure too (lib.sh)
cwd="$WORK/cwd"
mkdir -p "$cwd"
case "$prefix" in "$SRC"/* | "$BUILD"/*) fail "the prefix $prefix is inside the checkout" ;; esac

start_ns=$(date +%s%N)
"$CMAKE" --install "$BUILD" --prefix "$prefix" >"$WORK/install.log" 2>&1 || { tail -20 "$WORK/install.log"; fail "cmake --install failed"; }
echo "install: $(( ($(date +%s%N) - start_ns) / 1000000 )) ms, $(du -sh "$prefix" | cut -f1) in $prefix"

source "$(dirname "${BASH_SOURCE[0]}")/hide_checkout.sh"

tandem="$prefix/bin/tandem"
isolated "$tandem" --version >"$WORK/version.txt" 2>&1 || { cat "$WORK/version.txt"; fail "tandem --version failed"; }
cat "$WORK/version.txt"
grep -q "^tandem [0-9][0-9.]* (commit [^)]*)$" "$WORK/version.txt" || fail "--version names no version and commit"
for dds in "${vendors[@]}"; do
  grep -q "^$dds: " "$WORK/version.txt" || fail "--version names no $dds version"
done

acquire_domain
for dds in "${vendors[@]}"; do
  isolated "$tandem" run --scenario "$prefix/share/tandem/scenarios/figure-eight.json" --dds "$dds" --domain "$DOMAIN" \
    --duration-s 5 --runs-dir runs --name "fe-$dds" --no-progress --record >"$WORK/run-$dds.log" 2>&1 ||
    { tail -20 "$WORK/run-$dds.log"; fail "the installed tandem's $dds run failed"; }
  run="$cwd/runs/fe-$dds"
  grep -q '"exit": "done"' "$run/summary.json" || fail "$dds: the summary does not say done"
  [ -s "$run/run.mcap" ] || fail "$dds: no recording"
  isolated "$tandem" info "runs/fe-$dds/run.mcap" >"$WORK/info-$dds.txt" 2>&1 ||
    { cat "$WORK/info-$dds.txt"; fail "$dds: tandem info failed"; }
  grep -q 'tandem/vehicle_state' "$WORK/info-$dds.txt" || { cat "$WORK/info-$dds.txt"; fail "$dds: tandem info lists no vehicle states"; }
  grep -q "deployment_file = $prefix/share/tandem/deploy/single-process.json$" "$WORK/info-$dds.txt" ||
    { cat "$WORK/info-$dds.txt"; fail "$dds: the default deployment did not come from the prefix's data directory"; }
  isolated "$tandem" report "runs/fe-$dds/run.mcap" -o "report-$dds" --no-png >"$WORK/report-$dds.log" 2>&1 ||
    { tail -20 "$WORK/report-$dds.log"; fail "$dds: tandem report failed"; }
  [ -s "$cwd/report-$dds/index.html" ] || fail "$dds: the report wrote no index.html"
  echo "$dds: run done, $(stat -c %s "$run/run.mcap") bytes recorded, report $(stat -c %s "$cwd/report-$dds/index.html") bytes"
done
for ((i = 1; i < ${#vendors[@]}; i++)); do
  compare_digests "$cwd/runs/fe-${vendors[0]}" "$cwd/runs/fe-${vendors[$i]}"
done
echo "PASS"
