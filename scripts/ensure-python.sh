#!/usr/bin/env bash
# Installs those of the named PyPI packages (`name` or `name==version`) that python3 lacks,
# in one pip call: into the user's or the system's environment, and where Debian marks the
# system's Python as externally managed (PEP 668), with --break-system-packages (the
# machines the tests run on are throwaway ones). A lock keeps the test command's stages,
# which run side by side, from calling pip at the same time.
#
#   scripts/ensure-python.sh pyarrow schemathesis==4.32.5
#
# A package is present when its distribution is installed (importlib.metadata) at the
# version named, if one is.
set -euo pipefail
present() {
  local name="${1%%==*}" version=""
  [ "$name" = "$1" ] || version="${1#*==}"
  local installed
  installed="$(python3 -c 'import importlib.metadata as m, sys; print(m.version(sys.argv[1]))' \
    "$name" 2>/dev/null)" || return 1
  [ -z "$version" ] || [ "$installed" = "$version" ]
}
exec 9> "${TMPDIR:-/tmp}/rattle-pip.lock"
flock 9
missing=()
for package in "$@"; do
  present "$package" || missing+=("$package")
done
[ "${#missing[@]}" -eq 0 ] && exit 0
echo "installing ${missing[*]} with pip"
python3 -m pip install --quiet "${missing[@]}" 2>/dev/null \
  || python3 -m pip install --quiet --break-system-packages "${missing[@]}"
