#!/usr/bin/env bash
# Installs every build and test dependency of cablefit from Debian's packages.
# Non-interactive and idempotent; run as root (or with sudo) on Debian 12.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  ninja-build           # builds: starts a test's objects before the libraries it links are done
  libceres-dev          # nonlinear least squares and Jets (fit/, Jet tests)
  libeigen3-dev         # dense linear algebra (implicit integrator, statics)
  libhdf5-dev           # simulation results readable by h5py
  libfccp-dev           # fast-cpp-csv-parser: reading measured histories
  libgtest-dev          # test harness
  libbenchmark-dev      # benchmarks that print tables
  libtomlplusplus-dev   # case files (TOML) with line/column in errors
  libcli11-dev          # command line parsing with --help on every subcommand
  nlohmann-json3-dev    # JSON outputs (fit.json, metrics.json) and meta.json input
  python3-h5py          # tests check that h5py opens our HDF5 files with no custom code
  libplplot-dev         # report figures: PLplot's SVG device, inlined into index.html
  nettle-dev            # SHA-256 of case and data files in report provenance
  chromium              # the report test opens index.html in headless Chromium
  python3-jsonschema    # the report test checks metrics.json against docs/metrics.schema.json
  python3-html5lib      # the report test parses index.html by the HTML5 algorithm: no parse error
  tidy                  # and HTML Tidy finds nothing to warn of
  clang                 # the sanitizer tree (scripts/sanitizer-tree.sh): twice as fast as GCC there, and libFuzzer
  libclang-rt-14-dev    # libFuzzer, ASan and UBSan runtimes (libclang_rt.fuzzer-x86_64.a)
  slurm-wlm             # campaigns as job arrays: the test command starts a single-node Slurm
  munge                 # Slurm's authentication, for that single node
  parallel              # campaigns with GNU parallel (DIR/parallel.sh), and its test
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi
SUDO=""
[[ $(id -u) -ne 0 ]] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: installed ${missing[*]}"
