#!/usr/bin/env bash
# Installs every Debian package annevo needs to build, test, benchmark and render.
# Idempotent: packages already present are skipped by apt-get.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git file
  clang                      # libFuzzer targets of the file readers (scripts/fuzz.sh, docs/fuzzing.md)
  libgtest-dev libgmock-dev libbenchmark-dev
  libgraphviz-dev graphviz   # NNInput / NNOutput (cgraph, gvc)
  libtinyxml2-dev            # scenario files
  libode-dev                 # swarmsim physics
  libopenscenegraph-dev openscenegraph  # swarmsim pictures
  xvfb xauth libgl1-mesa-dri # offscreen rendering without a screen
  libcli11-dev               # command lines
  nlohmann-json3-dev         # JSON output
  # annevo net export: the golden tests compile the exported C for aarch64 (run
  # under qemu-aarch64) and for a Cortex-M4 (bench/cortex_m4 runs it under
  # qemu-system-arm, newlib's semihosting start-up)
  gcc-aarch64-linux-gnu libc6-dev-arm64-cross qemu-user
  gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm
  librsvg2-dev               # annevo report --figures: charts as PNG
  chromium libpng-dev        # the report's browser test (ctest -L browser)
  libeigen3-dev              # CMA-ES linear algebra (evo)
  libelf-dev                 # swarmsim reads a plugin's ELF symbols before dlopen
  libssl-dev                 # SHA-256 (libcrypto) of the files in a run's manifest
  libopenmpi-dev openmpi-bin # annevo benchmark/experiment over MPI ranks (docs/cluster.md; ctest -L mpi)
  python3-scipy python3-matplotlib  # docs/results/swarm_summary.py: Mann-Whitney U and the plot of docs/results/swarm.md
  # ROS 1: annevo-robot and swarmsim --ros (docs/real-robot.md); roscore for
  # the ros tests
  libroscpp-dev libstd-msgs-dev libsensor-msgs-dev libgeometry-msgs-dev libros-rosgraph-msgs-dev ros-core
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update
$SUDO apt-get install -y --no-install-recommends "${missing[@]}"
