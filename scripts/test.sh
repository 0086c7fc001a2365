#!/usr/bin/env bash
# Installs what is missing, builds Vantage and runs the test suite. Extra arguments go to ctest,
# e.g. `scripts/test.sh -L slow` for the slow tests.
#
#   scripts/test.sh                                Release in build/release, every label but `slow`
#   scripts/test.sh --sanitize address,undefined   ASan + UBSan in build/asan (clang, the tree the
#                                                  fuzzers share): the unit, property and
#                                                  integration labels
#   scripts/test.sh --sanitize thread              TSan in build/tsan (clang): the determinism label
#                                                  (every test that runs work on several threads and
#                                                  compares)
#
# The sanitizer trees are built at -O1 with line tables, and only the test program and the `vantage`
# program it runs. A sanitizer report fails the test it occurs in (docs/RELIABILITY.md).
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
SANITIZE=""
if [ "${1:-}" = "--sanitize" ]; then
  SANITIZE="${2:?--sanitize needs address,undefined or thread}"
  shift 2
fi
DEFAULT_CTEST=(-LE slow)
TARGETS=()
EXTRA_PACKAGES=()
case "$SANITIZE" in
  "") ;;
  address,undefined | undefined,address)
    use_asan_tree
    TARGETS=(vantage_tests)
    EXTRA_PACKAGES=(clang)
    # The embedding check builds a consumer against the installed, uninstrumented package: not for
    # a sanitizer tree. Determinism runs under TSan instead.
    DEFAULT_CTEST=(-L "unit|property|integration" -LE slow -E consumer_project)
    ;;
  thread)
    # clang: its ignorelist leaves TBB's header code as uninstrumented as libtbb.so
    # (cmake/tsan_ignorelist.txt). ignore_noninstrumented_modules: the memcpy, memset and malloc
    # that Debian's uninstrumented libraries (libtbb, libembree, libstdc++'s own code) call are not
    # checked either, as TSan cannot see those libraries' other accesses (docs/RELIABILITY.md).
    BUILD_DIR="${VANTAGE_BUILD_DIR:-$VANTAGE_ROOT/build/tsan}"
    CMAKE_ARGS=(-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo
                "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG"
                -DVANTAGE_SANITIZE=thread -DVANTAGE_BUILD_BENCH=OFF -DVANTAGE_BUILD_PYTHON=OFF)
    if [ -f "$BUILD_DIR/CMakeCache.txt" ] && ! grep -q '^CMAKE_CXX_COMPILER:.*clang' "$BUILD_DIR/CMakeCache.txt"; then
      echo "$BUILD_DIR was configured with GCC, before the TSan tree was built with clang: remove it" >&2
      exit 2
    fi
    TARGETS=(vantage_tests)
    EXTRA_PACKAGES=(clang)
    DEFAULT_CTEST=(-L determinism -LE slow)
    export TSAN_OPTIONS="${TSAN_OPTIONS:-halt_on_error=1 history_size=7 second_deadlock_stack=1 ignore_noninstrumented_modules=1 suppressions=$VANTAGE_ROOT/tests/tsan.supp}"
    ;;
  *)
    echo "scripts/test.sh: --sanitize takes address,undefined or thread, got '$SANITIZE'" >&2
    exit 2
    ;;
esac
install_packages "${EXTRA_PACKAGES[@]}"
configure_and_build "${TARGETS[@]}"
if [ $# -eq 0 ]; then set -- "${DEFAULT_CTEST[@]}"; fi
say "running the tests (ctest $*)${SANITIZE:+ under $SANITIZE}"
cd "$BUILD_DIR"
ctest --output-on-failure -j "$JOBS" --timeout 1500 "$@"
