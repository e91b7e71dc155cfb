#!/usr/bin/env bash
# Installs those of the named packages that the machine lacks, in one call: Debian's with
# apt-get, or with --pip the PyPI packages (`name` or `name==version`) python3 lacks. A lock
# keeps the test command's stages, which run side by side, from calling apt-get or pip at
# the same time (dpkg refuses a second one).
#
#   scripts/ensure-packages.sh chromium-headless-shell postgresql nodejs npm
#   scripts/ensure-packages.sh --pip pyarrow schemathesis==4.32.5
#
# What counts as present is what the scripts use: the browser the browser tests launch
# (CHROMIUM, default /usr/bin/chromium-headless-shell; /usr/bin/chromium for the full
# browser), PostgreSQL's initdb, node, npm and python3 on the PATH, python3's pip
# (Node.js or Python from elsewhere, NodeSource's or pyenv's say, is kept); a PyPI package
# when its distribution is installed (importlib.metadata) at the version named, if one is.
# pip installs into the user's or the system's environment, and where Debian marks the
# system's Python as externally managed (PEP 668), with --break-system-packages (the
# machines the tests run on are throwaway ones).
set -euo pipefail
present() {
  case "$1" in
    chromium-headless-shell) [ -x "${CHROMIUM:-/usr/bin/chromium-headless-shell}" ] ;;
    postgresql) ls /usr/lib/postgresql/*/bin/initdb >/dev/null 2>&1 ;;
    nodejs) command -v node >/dev/null ;;
    npm) command -v npm >/dev/null ;;
    python3) command -v python3 >/dev/null ;;
    python3-pip) python3 -m pip --version >/dev/null 2>&1 ;;
    *) dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q 'ok installed' ;;
  esac
}
present_pip() {
  local name="${1%%==*}" version="" installed
  [ "$name" = "$1" ] || version="${1#*==}"
  installed="$(python3 -c 'import importlib.metadata as m, sys; print(m.version(sys.argv[1]))' \
    "$name" 2>/dev/null)" || return 1
  [ -z "$version" ] || [ "$installed" = "$version" ]
}
tool=apt
if [ "${1:-}" = --pip ]; then
  tool=pip
  shift
fi
exec 9> "${TMPDIR:-/tmp}/rattle-$tool.lock"
flock 9
missing=()
for package in "$@"; do
  if [ "$tool" = pip ]; then present_pip "$package"; else present "$package"; fi \
    || missing+=("$package")
done
[ "${#missing[@]}" -eq 0 ] && exit 0
if [ "$tool" = pip ]; then
  echo "installing ${missing[*]} with pip"
  python3 -m pip install --quiet "${missing[@]}" 2>/dev/null \
    || python3 -m pip install --quiet --break-system-packages "${missing[@]}"
  exit 0
fi
echo "installing Debian's ${missing[*]} with apt-get"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
# Without the packages' recommendations: chromium-headless-shell alone recommended 96 more
# (printing, Samba, GTK 3, avahi, upower, Perl's web modules), which the headless tests never
# use; 19 packages in 8.0 s instead of 115 in 15.7 s, idle machine (docs/performance.md).
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
