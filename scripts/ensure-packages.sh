#!/usr/bin/env bash
# Installs those of the named Debian packages that the machine lacks, in one apt-get call.
# A lock keeps the test command's stages, which run side by side, from calling apt-get at
# the same time (dpkg refuses a second one).
#
#   scripts/ensure-packages.sh chromium postgresql nodejs npm
#
# What counts as present is what the scripts use: the chromium binary (CHROMIUM, default
# /usr/bin/chromium), PostgreSQL's initdb, node, npm and python3 on the PATH, python3's pip
# (Node.js or Python from elsewhere, NodeSource's or pyenv's say, is kept).
set -euo pipefail
present() {
  case "$1" in
    chromium) [ -x "${CHROMIUM:-/usr/bin/chromium}" ] ;;
    postgresql) ls /usr/lib/postgresql/*/bin/initdb >/dev/null 2>&1 ;;
    nodejs) command -v node >/dev/null ;;
    npm) command -v npm >/dev/null ;;
    python3) command -v python3 >/dev/null ;;
    python3-pip) python3 -m pip --version >/dev/null 2>&1 ;;
    *) dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q 'ok installed' ;;
  esac
}
exec 9> "${TMPDIR:-/tmp}/rattle-apt.lock"
flock 9
missing=()
for package in "$@"; do
  present "$package" || missing+=("$package")
done
[ "${#missing[@]}" -eq 0 ] && exit 0
echo "installing Debian's ${missing[*]} with apt-get"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq "${missing[@]}" >/dev/null
