#!/usr/bin/env bash
# Installs every Debian 12 package aeroid needs to build, test and run.
# Idempotent: packages already present are left alone; safe to run again.
# Usage (as root): tools/setup-debian.sh [--bench] [--fuzz]   (--bench adds R's
# leaps package for the subset-regression comparison benchmark; --fuzz adds
# clang and its libFuzzer/sanitizer runtimes for tools/fuzz.sh)
# The validation report's plotting library, plotly.js, comes from npm (Node
# and npm come with the machine image; Debian's npm is not installed) into
# tools/report/node_modules, pinned by tools/report/package.json; headless
# Chromium (Debian's chromium) is what the report test opens the pages in.
set -euo pipefail
cd "$(dirname "$0")/.."

# plotly.js for the validation report: installed once, checked every run.
install_plotly() {
  local js=tools/report/node_modules/plotly.js-dist-min/plotly.min.js
  if [[ -s "$js" ]]; then
    echo "setup-debian: plotly.js present ($js)"
    return 0
  fi
  if ! command -v npm >/dev/null 2>&1; then
    echo "setup-debian: npm not found; the validation report needs plotly.js from npm" >&2
    echo "setup-debian: install Node.js with npm, then run this script again" >&2
    return 1
  fi
  echo "setup-debian: installing plotly.js into tools/report/node_modules"
  npm install --prefix tools/report --no-audit --no-fund --loglevel=error
  [[ -s "$js" ]] || { echo "setup-debian: npm did not install $js" >&2; return 1; }
}

packages=(
  build-essential cmake ninja-build pkg-config git ccache
  libeigen3-dev libtbb-dev libhdf5-dev hdf5-tools
  libsuitesparse-dev libceres-dev libgoogle-glog-dev libgflags-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev libspdlog-dev libfmt-dev libtomlplusplus-dev
  libpugixml-dev libmatio-dev zlib1g-dev libsqlite3-dev libssl-dev
  chromium fonts-liberation
  snakemake
)
for arg in "$@"; do
  case "$arg" in
    --bench) packages+=(r-base-core r-cran-leaps) ;;
    --fuzz) packages+=(clang libclang-rt-dev) ;;
    *) echo "setup-debian: unknown argument '$arg' (--bench, --fuzz)" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "setup-debian: all ${#packages[@]} packages already installed"
  install_plotly
  exit 0
fi

if [[ $(id -u) -ne 0 ]]; then
  echo "setup-debian: missing packages: ${missing[*]}" >&2
  echo "setup-debian: run this script as root (or with sudo) to install them" >&2
  exit 1
fi

echo "setup-debian: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
install_plotly
echo "setup-debian: done"
