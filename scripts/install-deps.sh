#!/usr/bin/env bash
# Installs the Debian 12 packages zerog builds against. Idempotent: packages already present
# are left alone, and apt-get is not called at all when nothing is missing.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libbullet-dev        # Bullet 3.24; the project links its double-precision (-float64) build
  libeigen3-dev        # linear algebra, quaternions
  libfcl-dev           # contact queries: broadphase, narrowphase, distances
  libyaml-cpp-dev      # scene files, with line numbers for error messages
  libcli11-dev         # command line
  liburdfdom-dev       # arm descriptions in URDF (the ROS-standard robot format)
  libtinyxml-dev       # urdfdom's XML parser: lines of URDF elements in error messages
  libassimp-dev        # URDF mesh files (STL, OBJ, COLLADA) of arm links
  liborocos-kdl-dev    # arm kinematics: forward kinematics, Jacobians, inverse kinematics
  nlohmann-json3-dev   # summary.json, events.jsonl
  libgtest-dev         # test suite
  libbenchmark-dev     # kernel benchmarks (bench/)
  libopenmpi-dev openmpi-bin  # zerog batch under mpirun, across cluster nodes
  python3-matplotlib   # zerog plot (figures and report.html), headless
  pybind11-dev         # the Python module zerog (python/): C++ bindings, header-only
  python3-dev          # the Python module: the headers it compiles against
  python3-numpy        # the Python module: states and timeseries as numpy arrays
  python3-pytest       # the Python module's tests (tests/python/), run by ctest
  libosmesa6-dev libgl-dev  # zerog render: OSMesa's OpenGL 4.5 core context (llvmpipe), GL headers
  libegl-dev libegl-mesa0   # zerog render: the EGL surfaceless backend (Mesa 25.1 drops OSMesa)
  libfreetype-dev fonts-dejavu-core  # zerog render: real text in the HUD
  libpng-dev           # zerog render: PNG frames
  ffmpeg               # zerog render: H.264 MP4 from the frames (optional at run time)
  clang libclang-rt-14-dev  # scripts/fuzz.sh: clang 14 with the libFuzzer and sanitizer runtimes
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
echo "install-deps: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
