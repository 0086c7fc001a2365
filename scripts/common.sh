# Shared by scripts/mission.sh, scripts/test.sh, scripts/bench.sh and scripts/fuzz.sh: installs the
# Debian packages Vantage builds against (only those missing), then configures and builds a tree:
# by default the Release tree in build/release; a caller may set BUILD_DIR and CMAKE_ARGS first.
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

configure_and_build() {
  # Extra arguments are build targets; none builds everything.
  if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
    local launcher=()
    # ccache: CI and each tree (release, asan, fuzz) rebuild the same sources; paths are taken relative
    # to the checkout so that a fresh clone elsewhere hits the same entries.
    if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
    say "configuring $BUILD_DIR (${CMAKE_ARGS[*]})"
    cmake -S "$VANTAGE_ROOT" -B "$BUILD_DIR" -G Ninja "${launcher[@]}" "${CMAKE_ARGS[@]}"
  else
    say "reusing the build in $BUILD_DIR"
  fi
  say "building ${*:-all targets} with $JOBS jobs"
  cmake --build "$BUILD_DIR" -j "$JOBS" ${1:+--target "$@"}
}
