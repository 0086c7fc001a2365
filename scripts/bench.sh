#!/usr/bin/env bash
# Installs what is missing, builds Vantage in Release and runs every benchmark executable.
# Extra arguments go to each Google Benchmark binary (e.g. --benchmark_filter=Embree).
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
install_packages
configure_and_build
for b in "$BUILD_DIR"/bench/bench_*; do
  [ -x "$b" ] || continue
  say "running $(basename "$b") $*"
  "$b" "$@"
done
