# Shared by scripts/mission.sh, scripts/test.sh and scripts/bench.sh: installs the Debian packages
# Vantage builds against (only those missing), then configures and builds the Release tree in
# build/release. Sourced, not run.
set -euo pipefail

VANTAGE_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${VANTAGE_BUILD_DIR:-$VANTAGE_ROOT/build/release}"
JOBS="${VANTAGE_JOBS:-$(nproc)}"

VANTAGE_PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev liboctomap-dev libembree-dev libtbb-dev
  libompl-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  libassimp-dev libnanoflann-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libbz2-dev
  libstb-dev catch2 libbenchmark-dev
  pybind11-dev python3-dev python3-numpy python3-pytest
)

say() { printf '==> %s\n' "$*"; }

install_packages() {
  local missing=()
  for p in "${VANTAGE_PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -eq 0 ]; then
    say "all ${#VANTAGE_PACKAGES[@]} Debian packages already installed"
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
    say "configuring $BUILD_DIR (Release)"
    cmake -S "$VANTAGE_ROOT" -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release
  else
    say "reusing the build in $BUILD_DIR"
  fi
  say "building ${*:-all targets} with $JOBS jobs"
  cmake --build "$BUILD_DIR" -j "$JOBS" ${1:+--target "$@"}
}
