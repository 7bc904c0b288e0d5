# Shared by scripts/setup and scripts/test: the Debian packages reorient needs and the build step.
# Sourced, not executed.

REORIENT_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
REORIENT_BUILD="${REORIENT_BUILD:-$REORIENT_ROOT/build}"

# Debian 12 packages: compiler and build tools, then the libraries of docs/architecture.md.
REORIENT_PACKAGES=(
  g++ cmake make pkg-config
  libeigen3-dev libcgal-dev libgmp-dev libmpfr-dev libceres-dev libopencv-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  catch2 librapidcheck-dev libbenchmark-dev
)

# What scripts/fuzz needs on top of cmake and the readers' libraries: clang, its libFuzzer, ASan and UBSan
# runtimes (libclang-rt-14-dev, which clang only recommends) and llvm-symbolizer (llvm) for reports with
# file and line.
REORIENT_FUZZ_PACKAGES=(
  clang libclang-rt-14-dev llvm
  cmake make libeigen3-dev libopencv-dev libyaml-cpp-dev nlohmann-json3-dev
)

# What only the wings, examples and tests look for: the core-only build configures with every one of them
# disabled (CMAKE_DISABLE_FIND_PACKAGE_<name>=ON), which shows it needs none of them.
REORIENT_WING_PACKAGES=(CGAL Ceres OpenCV yaml-cpp nlohmann_json CLI11 Catch2 rapidcheck benchmark)

reorient_log() { printf '[reorient] %s\n' "$*" >&2; }

# Runs a command with its output in the file LOG; shows that output only when the command fails.
reorient_quietly() {
  local log="$1"
  shift
  if ! "$@" >"$log" 2>&1; then
    cat "$log" >&2
    reorient_log "failed: $*"
    return 1
  fi
}

# Installs whichever of the given packages (default: REORIENT_PACKAGES) are missing; does nothing (and
# needs no network) when all are present.
reorient_ensure_packages() {
  local wanted=("$@")
  [ ${#wanted[@]} -gt 0 ] || wanted=("${REORIENT_PACKAGES[@]}")
  local missing=()
  for p in "${wanted[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -eq 0 ]; then
    reorient_log "all ${#wanted[@]} Debian packages present"
    return 0
  fi
  reorient_log "installing missing Debian packages: ${missing[*]}"
  local sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { reorient_log "run as root (or install sudo): apt-get is needed"; return 1; }
    sudo="sudo"
  fi
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

# Configures (first time) and builds into $REORIENT_BUILD; incremental afterwards.
reorient_build() {
  if [ ! -f "$REORIENT_BUILD/CMakeCache.txt" ]; then
    cmake -S "$REORIENT_ROOT" -B "$REORIENT_BUILD" -DCMAKE_BUILD_TYPE=Release >&2
  fi
  cmake --build "$REORIENT_BUILD" -j "$(nproc)" >&2
}

# Installs the header-only core alone (REORIENT_CORE_ONLY=ON, every wing package disabled) from
# $REORIENT_BUILD/core-only into a temporary prefix, then configures examples/consumer against that prefix
# in $REORIENT_BUILD/consumer, builds it and runs it. Fails if any step or the consumer's checks fail.
reorient_check_consumer() (
  core_build="$REORIENT_BUILD/core-only"
  consumer_build="$REORIENT_BUILD/consumer"
  disabled=()
  for p in "${REORIENT_WING_PACKAGES[@]}"; do disabled+=("-DCMAKE_DISABLE_FIND_PACKAGE_$p=ON"); done
  prefix="$(mktemp -d "${TMPDIR:-/tmp}/reorient-core.XXXXXX")" || return 1
  trap 'rm -rf "$prefix"' EXIT
  mkdir -p "$REORIENT_BUILD"

  reorient_log "installing the core alone (REORIENT_CORE_ONLY=ON, no wing packages) into $prefix"
  reorient_quietly "$core_build.log" cmake -S "$REORIENT_ROOT" -B "$core_build" -DREORIENT_CORE_ONLY=ON \
    --no-warn-unused-cli "${disabled[@]}" || return 1
  reorient_quietly "$core_build.log" cmake --build "$core_build" || return 1
  reorient_quietly "$core_build.log" cmake --install "$core_build" --prefix "$prefix" || return 1

  reorient_log "building examples/consumer against the installed core"
  # -U reorient_DIR: find the package in this run's prefix, not the one cached by the previous run.
  reorient_quietly "$consumer_build.log" cmake -S "$REORIENT_ROOT/examples/consumer" -B "$consumer_build" \
    -DCMAKE_BUILD_TYPE=Release -U reorient_DIR -DCMAKE_PREFIX_PATH="$prefix" --no-warn-unused-cli \
    "${disabled[@]}" || return 1
  reorient_quietly "$consumer_build.log" cmake --build "$consumer_build" || return 1
  if ! "$consumer_build/reorient_consumer"; then
    reorient_log "FAILED: examples/consumer against the installed core (see the lines above)"
    return 1
  fi
)
