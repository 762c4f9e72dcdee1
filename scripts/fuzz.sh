#!/usr/bin/env bash
# Runs every libFuzzer target of the fuzz preset (tests/fuzz) for FUZZ_SECONDS each
# (default 60), starting from the project's example inputs and the reference files of
# other tools in tests/data. A crash, leak, hang (10 s per input) or undefined
# behaviour fails the run; the input that caused it is kept in build-fuzz/findings/TARGET/
# and can be replayed with build-fuzz/bin/TARGET FILE.
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=${FUZZ_SECONDS:-60}
bin=build-fuzz/bin

# Seed inputs per target (globs that match nothing are skipped).
declare -A seeds=(
  [dbc_fuzz]="configs/*.dbc configs/*/*.dbc tests/data/dbc/*.dbc tests/data/dbc/cantools/*.dbc"
  [candump_fuzz]="tests/data/trace/*.log tests/data/can-logs/*.log"
  [asc_fuzz]="tests/data/trace/*.asc tests/data/can-logs/*.asc"
  [blf_fuzz]="tests/data/trace/*.blf tests/data/can-logs/*.blf"
  [scenario_fuzz]="configs/*.toml configs/*/*.toml"
  [mf4_fuzz]="tests/data/mf4/*.mf4"
)

failed=()
for target in dbc_fuzz candump_fuzz asc_fuzz blf_fuzz scenario_fuzz mf4_fuzz; do
  corpus=build-fuzz/corpus/$target
  findings=build-fuzz/findings/$target
  mkdir -p "$corpus" "$findings"
  shopt -s nullglob
  for f in ${seeds[$target]}; do cp -n "$f" "$corpus/" 2>/dev/null || true; done
  shopt -u nullglob
  echo "fuzz: $target for ${seconds}s ($(ls "$corpus" | wc -l) inputs to start from)"
  if ! "$bin/$target" "$corpus" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=4096 -max_len=65536 \
      -artifact_prefix="$findings/" -print_final_stats=1 >"build-fuzz/$target.log" 2>&1; then
    echo "fuzz: $target FAILED, see build-fuzz/$target.log and $findings/" >&2
    grep -E "^(==[0-9]+==ERROR|SUMMARY)" "build-fuzz/$target.log" | head -5 >&2 || true
    failed+=("$target")
  else
    grep -E "^stat::number_of_executed_units" "build-fuzz/$target.log" | sed "s/^/fuzz: $target /" || true
  fi
done
[[ ${#failed[@]} -eq 0 ]] || { echo "fuzz: failed: ${failed[*]}" >&2; exit 1; }
echo "fuzz: no findings"
