#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz, clang with ASan + UBSan) in build/asan, the tree the
# sanitizer test run shares (scripts/common.sh, use_asan_tree), and runs each for SECONDS (default
# 60), two at a time (VANTAGE_JOBS), e.g. `scripts/fuzz.sh 30` as CI does.
# Each target grows its corpus in build/asan/fuzz/corpus/<target>, starting from the committed seeds
# in tests/fuzz/corpus/<target> and the regression inputs in tests/data/fuzz/<target>; an input that
# crashes, leaks, trips UBSan, runs out of memory (2 GB) or time (10 s) is saved in
# build/asan/fuzz/findings/<target>/ and makes the script fail. Extra arguments name the targets to
# run. Each run appends "date target seconds executions corpus_files corpus_bytes status" to
# build/asan/fuzz/runs.tsv (the totals in docs/RELIABILITY.md).
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
SECONDS_EACH="${1:-60}"
shift || true
use_asan_tree
FUZZ_DIR="$BUILD_DIR/fuzz"
TARGETS=(fuzz_octree_bt fuzz_octree_ot fuzz_pcd fuzz_ply fuzz_xyz fuzz_bz2 fuzz_candidates_csv
         fuzz_scene_file fuzz_config_tree)
if [ $# -gt 0 ]; then TARGETS=("$@"); fi

install_packages clang
configure_and_build fuzzers

run_one() {
  local t="$1" bin="$BUILD_DIR/tests/fuzz/$1"
  local corpus="$FUZZ_DIR/corpus/$t" findings="$FUZZ_DIR/findings/$t" log="$FUZZ_DIR/logs/$t.log"
  mkdir -p "$corpus" "$findings" "$(dirname "$log")"
  local seeds=("$VANTAGE_ROOT/tests/fuzz/corpus/$t")
  [ -d "$VANTAGE_ROOT/tests/data/fuzz/$t" ] && seeds+=("$VANTAGE_ROOT/tests/data/fuzz/$t")
  local status=0
  # New inputs go to the first corpus directory only; the committed seeds are read, never written.
  (cd "$findings" && TMPDIR=/dev/shm "$bin" -max_total_time="$SECONDS_EACH" -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$findings/" "$corpus" "${seeds[@]}") >"$log" 2>&1 || status=$?
  local execs files bytes
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  files=$(find "$corpus" -type f | wc -l)
  bytes=$(du -sb "$corpus" | cut -f1)
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$(date -u +%FT%TZ)" "$t" "$SECONDS_EACH" "${execs:-0}" "$files" "$bytes" \
      "$status" >>"$FUZZ_DIR/runs.tsv"
  if [ "$status" -ne 0 ]; then
    say "$t: FINDING (status $status), input in $findings, log $log"
    grep -m 3 -E "ERROR|runtime error|terminate called|SUMMARY" "$log" || true
    return 1
  fi
  say "$t: ${execs:-0} executions in ${SECONDS_EACH} s, corpus $files files ($bytes bytes), clean"
}
export -f run_one say
export BUILD_DIR FUZZ_DIR VANTAGE_ROOT SECONDS_EACH

say "fuzzing ${#TARGETS[@]} targets for ${SECONDS_EACH} s each, $JOBS at a time"
if printf '%s\n' "${TARGETS[@]}" | xargs -P "$JOBS" -I{} bash -c 'run_one "$@"' _ {}; then
  say "fuzzing clean"
else
  say "fuzzing found problems (see above)"
  exit 1
fi
