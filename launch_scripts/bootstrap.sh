#!/usr/bin/env bash
# bootstrap.sh: installs every Debian package the project needs, and the viewer's npm packages
# (viewer/package-lock.json), and nothing when all is there.
# Idempotent and quiet: prints only what it installs. Needs root (or sudo) to install.
set -euo pipefail
case ${1:-} in -h|--help) sed -n '2,3p' "$0"; exit 0 ;; esac

packages=(
  cmake ninja-build g++ pkg-config
  libfastrtps-dev libfastcdr-dev libfoonathan-memory-dev fastddsgen fastdds-tools
  libeigen3-dev libbullet-dev libprotobuf-dev protobuf-compiler
  libgtest-dev libgmock-dev libcli11-dev liburdfdom-dev libmujoco-dev
  iproute2 procps util-linux python3 xz-utils nodejs chromium openssl
)
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# Debian's nodejs comes without npm; other builds of nodejs bring their own
command -v npm >/dev/null 2>&1 || missing+=(npm)

if [ ${#missing[@]} -gt 0 ]; then
  echo "bootstrap: installing ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  echo "bootstrap: done"
fi

# the viewer's npm packages, exactly as locked; again only when the lock file changed
viewer=$root/viewer
if ! cmp -s "$viewer/package-lock.json" "$viewer/node_modules/.ihu-installed-lock"; then
  echo "bootstrap: installing the viewer's npm packages (viewer/package-lock.json)"
  (cd "$viewer" && npm ci --no-audit --no-fund --loglevel=error >/dev/null)
  cp "$viewer/package-lock.json" "$viewer/node_modules/.ihu-installed-lock"
fi
