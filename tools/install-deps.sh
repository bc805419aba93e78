#!/usr/bin/env bash
# Installs exactly the Debian 12 packages resbed needs. Idempotent: a package
# already installed is left alone, and nothing is fetched when all are there.
set -euo pipefail

packages=(
  # toolchain (lld: the linker, where installed; CMakeLists.txt)
  g++ cmake make pkg-config lld
  # middleware and code generators
  libfastrtps-dev fastddsgen fastdds-tools cyclonedds-dev cyclonedds-tools
  # numerics
  libeigen3-dev libsundials-dev libsdp-dev liblapack-dev libblas-dev
  # statistics of resbed sweep (Boost.Math, header-only: Student t quantiles)
  libboost-dev
  # configuration, CLI, logging, serialization, expressions
  libyaml-cpp-dev libcli11-dev libspdlog-dev nlohmann-json3-dev libmuparser-dev
  # SHA-256 of plugins in summary.json (libcrypto; Fast DDS links it already)
  libssl-dev
  # plant kind fmu: FMUs are zip archives (libzip) with a modelDescription.xml (pugixml)
  libzip-dev libpugixml-dev
  # DDS Security material of secured runs (CA, identities, signed documents: docs/security.md)
  libssl-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # plots, run directories' YAML (tools/runreader), the LMI cross-check, network
  # namespaces for multi-process tests, packet loss inside them (nftables: mp_loss,
  # tools/bench_step_cost.py)
  python3-matplotlib python3-numpy python3-yaml python3-cvxopt iproute2 util-linux nftables
  # Python agent and attack kinds (python/): the embedded interpreter, its binding and numpy
  pybind11-dev python3-pybind11 python3-dev
  # GNU parallel: runs the command lines of `resbed sweep --dry-run` (its test; docs/sweeps.md)
  parallel
  # a one-node Slurm cluster for the test of the sweep's job-array route (mp_sweep_slurm; docs/sweeps.md)
  slurmctld slurmd slurm-client munge
)

missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
