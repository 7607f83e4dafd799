#!/usr/bin/env bash
# Installs the Debian 12 packages this workspace builds and tests with.
# Idempotent: packages already present are skipped, so a second run costs one dpkg query.
# Usage: scripts/install_deps.sh   (as root, or with sudo available)
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake
  # fabl_core
  libeigen3-dev libyaml-cpp-dev libcli11-dev libfmt-dev nlohmann-json3-dev
  # fabl_idl and fabl_dds_node: Fast DDS, its code generator and ROS 2's message translator;
  # Cyclone DDS (and its idlc) as the second vendor of the interoperability test
  libfastrtps-dev fastddsgen rosidl-tools cyclonedds-dev cyclonedds-tools
  # fabl_dds_node's rosbag2 bags: sqlite3 storage, MCAP's zstd and lz4 chunks and its CRC32 (zlib)
  libsqlite3-dev libzstd-dev liblz4-dev zlib1g-dev
  # tests and benchmarks; qemu-user runs the portable build on an older CPU model (no AVX); iproute2
  # makes the multi-host test's network namespaces, fastdds-tools its discovery server
  libgtest-dev libgmock-dev googletest libbenchmark-dev qemu-user iproute2 fastdds-tools
  # scripts/fuzz.sh: clang's libFuzzer and sanitizer runtimes
  clang libclang-rt-14-dev
  # colcon (the command, as ROS users type it) and the extensions this workspace relies on; without
  # recursive-crawl colcon finds no packages and still exits 0
  colcon python3-colcon-core python3-colcon-recursive-crawl python3-colcon-cmake
  python3-colcon-ros python3-catkin-pkg
  python3-colcon-test-result python3-colcon-package-selection
  python3-colcon-parallel-executor python3-colcon-defaults python3-colcon-metadata
  python3-colcon-library-path python3-colcon-bash python3-colcon-output
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install_deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
