#!/usr/bin/env bash
# The build without the simulator (-DANNEVO_BUILD_SIM=OFF), as for a real
# robot: it must produce the network, evolution and task libraries, the annevo
# tool, the plugin SDK, the controllers library and the robot program
# annevo-robot (when ROS 1 is installed), and nothing it builds may link ODE
# or OpenSceneGraph (ldd shows it); annevo-robot also links no Graphviz
# layout library (libgvc: .dot files through libcgraph only). Run by the test suite (ctest label
# nosim) and by hand:  scripts/check_nosim.sh [BUILD_DIR]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build-nosim}
cmake -S "$root" -B "$build" -G Ninja -DANNEVO_BUILD_SIM=OFF -DANNEVO_BUILD_TESTS=OFF -DANNEVO_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" -j"$(nproc)" >/dev/null
status=0
for lib in src/annevo/libannevo_core.a src/ann/librtnn_base.a src/evo/libevo.a src/tasks/libtasks.a \
           src/controllers/libcontrollers.a src/tools/annevo src/robot/annevo-robot; do
  [ -e "$build/$lib" ] || { echo "check_nosim: $lib was not built" >&2; status=1; }
done
for exe in $(find "$build" -type f \( -perm -u+x -o -name '*.so' \) ! -name '*.sh' ! -path '*/CMakeFiles/*'); do
  if file "$exe" | grep -q ELF; then
    if ldd "$exe" | grep -Ei 'libode|libosg|libOpenThreads'; then
      echo "check_nosim: $exe links ODE or OpenSceneGraph" >&2
      status=1
    fi
  fi
done
if [ -e "$build/src/robot/annevo-robot" ] && ldd "$build/src/robot/annevo-robot" | grep -E 'libgvc'; then
  echo "check_nosim: annevo-robot links the Graphviz layout library (libgvc)" >&2
  status=1
fi
# Static libraries: no object refers to an ODE or OSG symbol.
for lib in $(find "$build" -name '*.a' ! -path '*/CMakeFiles/*'); do
  if nm -u "$lib" 2>/dev/null | grep -Eq ' (d[A-Z][A-Za-z]+|_ZN3osg)'; then
    echo "check_nosim: $lib refers to ODE or OpenSceneGraph symbols" >&2
    status=1
  fi
done
[ $status -eq 0 ] && echo "check_nosim: the no-simulator build links neither ODE nor OpenSceneGraph; annevo-robot no libgvc"
exit $status
