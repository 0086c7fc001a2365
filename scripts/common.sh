# Shared by scripts/mission.sh, scripts/test.sh, scripts/bench.sh and scripts/fuzz.sh: installs the
# Debian packages Vantage builds against (only those missing), then configures and builds a tree:
# by default the Release tree in build/release; a caller may set BUILD_DIR and CMAKE_ARGS first
# (use_asan_tree sets them for the ASan + UBSan tree).
# Sourced, not run.
set -euo pipefail

VANTAGE_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${VANTAGE_BUILD_DIR:-$VANTAGE_ROOT/build/release}"
JOBS="${VANTAGE_JOBS:-$(nproc)}"
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$VANTAGE_ROOT}"
CMAKE_ARGS=(-DCMAKE_BUILD_TYPE=Release)

VANTAGE_PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev liboctomap-dev libembree-dev libtbb-dev
  libompl-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  libassimp-dev libnanoflann-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libbz2-dev
  libstb-dev catch2 libbenchmark-dev ccache
  pybind11-dev python3-dev python3-numpy python3-pytest
  libopenmpi-dev openmpi-bin
)

say() { printf '==> %s\n' "$*"; }

install_packages() {
  # Extra arguments are further packages a caller needs (clang for the fuzzers).
  local missing=()
  for p in "${VANTAGE_PACKAGES[@]}" "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -eq 0 ]; then
    say "all $((${#VANTAGE_PACKAGES[@]} + $#)) Debian packages already installed"
    return
  fi
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  say "installing ${#missing[@]} missing Debian packages: ${missing[*]}"
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get update -q
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
}

use_asan_tree() {
  # The ASan + UBSan tree, build/asan, which scripts/test.sh --sanitize address,undefined (the test
  # suite) and scripts/fuzz.sh (the libFuzzer targets) share, so CI compiles the instrumented
  # libraries once. clang, as libFuzzer needs, which also compiles an instrumented tree in about a
  # third of GCC's time; -O1 with line tables for the reports. Every target gets ASan and UBSan; only
  # the loaders and the fuzz targets get libFuzzer's coverage instrumentation.
  BUILD_DIR="${VANTAGE_BUILD_DIR:-$VANTAGE_ROOT/build/asan}"
  CMAKE_ARGS=(-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo
              "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" -DVANTAGE_SANITIZE=address,undefined
              -DVANTAGE_BUILD_FUZZERS=ON -DVANTAGE_BUILD_BENCH=OFF -DVANTAGE_BUILD_PYTHON=OFF
              -DVANTAGE_WITH_MPI=OFF)  # OpenMPI's own allocations would read as leaks
  if [ -f "$BUILD_DIR/CMakeCache.txt" ] && ! grep -q '^VANTAGE_BUILD_FUZZERS:BOOL=ON$' "$BUILD_DIR/CMakeCache.txt"; then
    echo "$BUILD_DIR was configured before it was the shared clang tree (GCC, no fuzzers): remove it" >&2
    exit 2
  fi
  export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:strict_string_checks=1}"
  export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
}

configure_and_build() {
  # Extra arguments are build targets; none builds everything.
  if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
    local launcher=()
    # ccache: CI and each tree (release, asan) rebuild the same sources; paths are taken relative
    # to the checkout so that a fresh clone elsewhere hits the same entries.
    if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
    # VANTAGE_CMAKE_ARGS: further options for every new tree, e.g. -DVANTAGE_UNITY_BUILD=ON (CI).
    local extra=()
    read -r -a extra <<<"${VANTAGE_CMAKE_ARGS:-}"
    say "configuring $BUILD_DIR (${CMAKE_ARGS[*]} ${extra[*]})"
    cmake -S "$VANTAGE_ROOT" -B "$BUILD_DIR" -G Ninja "${launcher[@]}" "${CMAKE_ARGS[@]}" "${extra[@]}"
  else
    say "reusing the build in $BUILD_DIR"
  fi
  say "building ${*:-all targets} with $JOBS jobs"
  cmake --build "$BUILD_DIR" -j "$JOBS" ${1:+--target "$@"}
}
