#!/usr/bin/env bash
# Installs the Debian packages voxstore builds and tests with, only those missing.
# Idempotent: a second run installs nothing and says so. Uses sudo when not root.
#   install_deps.sh          what the README's test command needs
#   install_deps.sh --fuzz   also clang and its libFuzzer runtime (the fuzz build, tests/fuzz/)
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libboost-iostreams-dev libboost-program-options-dev
  libzstd-dev zlib1g-dev libpng-dev libturbojpeg0-dev nlohmann-json3-dev libxxhash-dev
  libopenexr-dev libopenmpi-dev openmpi-bin
  libgtest-dev libgmock-dev libbenchmark-dev
  libnifti2-dev libhdf5-dev libtiff-dev libgdcm-dev
  python3 python3-dev pybind11-dev python3-pytest python3-vtk9 python3-numpy python3-zstandard python3-xxhash
  python3-nibabel python3-h5py python3-tifffile python3-pydicom
  xvfb valgrind
  chromium chromium-driver python3-selenium
)
case "${1:-}" in
  "") ;;
  --fuzz) packages+=(clang libclang-rt-14-dev) ;;
  *) echo "install_deps: unknown option $1 (expected --fuzz)" >&2; exit 2 ;;
esac

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages already installed; nothing to do"
  exit 0
fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install_deps: not root and no sudo; install: ${missing[*]}" >&2; exit 1; }
  sudo_cmd=(sudo)
fi
echo "install_deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
