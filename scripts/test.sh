#!/usr/bin/env bash
# Installs what is missing, builds Vantage in Release and runs the test suite (all labels but
# `slow`). Extra arguments go to ctest, e.g. `scripts/test.sh -L slow` for the slow tests.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
install_packages
configure_and_build
say "running the tests (ctest -LE slow)"
cd "$BUILD_DIR"
if [ $# -eq 0 ]; then set -- -LE slow; fi
ctest --output-on-failure -j "$JOBS" --timeout 1500 "$@"
