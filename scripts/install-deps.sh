#!/usr/bin/env bash
# Installs the Debian packages vecusim needs to build, test and benchmark; with --fuzz
# also clang and its libFuzzer runtime (make fuzz), with --format clang-format (make
# format, make format-check), with --tidy clang-tidy (make tidy).
# Idempotent: when everything is present it prints nothing and returns at once.
set -euo pipefail

packages=(
  # build
  cmake ninja-build g++ make pkg-config
  # libraries
  libtomlplusplus-dev libeigen3-dev libfmt-dev libcli11-dev nlohmann-json3-dev libxxhash-dev
  libgtest-dev libgmock-dev libbenchmark-dev zlib1g-dev libzip-dev zipcmp zipmerge ziptool libpugixml-dev libcsv-dev
  libmuparser-dev
  # independent tools the tests compare against
  python3-can can-utils libxml2-utils
  # the FMI tests unpack and list FMUs with unzip and zipinfo
  unzip
)
for option in "$@"; do
  case $option in
    --fuzz) packages+=(clang libclang-rt-14-dev) ;;
    --format) packages+=(clang-format) ;;
    --tidy) packages+=(clang-tidy) ;;
    *) echo "install-deps: unknown argument '$option' (options: --fuzz, --format, --tidy)" >&2; exit 2 ;;
  esac
done

# One dpkg-query for all packages keeps the no-op case fast.
installed=$(dpkg-query -W -f='${Package} ${Status}\n' "${packages[@]}" 2>/dev/null | awk '/install ok installed/ {print $1}' || true)
missing=()
for p in "${packages[@]}"; do
  grep -qxF "$p" <<<"$installed" || missing+=("$p")
done
[[ ${#missing[@]} -eq 0 ]] && exit 0

sudo=()
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "install-deps: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  sudo=(sudo)
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get -o DPkg::Lock::Timeout=600 update -qq
"${sudo[@]}" apt-get -o DPkg::Lock::Timeout=600 install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
