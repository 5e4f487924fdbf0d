#!/usr/bin/env bash
# Builds the Debian package tandem_<version>_amd64.deb (cmake/TandemPackage.cmake) and prints
# its path.
#   package.sh [OUTPUT_DIR]
# Builds only the tandem target and the libraries find_package(tandem) exports
# (tandem_exported) into build/ (TANDEM_BUILD_DIR overrides) with deploy/build.sh, which also
# installs the report program's npm packages that the package carries, then runs cpack there.
# The package is written to OUTPUT_DIR (default: the build directory).
# Install it with: apt-get install ./tandem_<version>_amd64.deb
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${TANDEM_BUILD_DIR:-$repo/build}"
out="${1:-$build}"
"$repo/deploy/build.sh" --target tandem --target tandem_exported
command -v dpkg-shlibdeps >/dev/null || { echo "package.sh: dpkg-shlibdeps is missing (apt-get install dpkg-dev)" >&2; exit 1; }
mkdir -p "$out"
out="$(cd "$out" && pwd)"
log="$build/cpack-deb.log"
(cd "$build" && cpack -G DEB -B "$out" >"$log" 2>&1) || { tail -30 "$log" >&2; echo "package.sh: cpack failed (log: $log)" >&2; exit 1; }
# CPack leaves its staging tree beside the package.
rm -rf "$out/_CPack_Packages"
deb="$(sed -n 's/^CPack: - package: \(.*\.deb\) generated\.$/\1/p' "$log")"
[ -f "$deb" ] || { cat "$log" >&2; echo "package.sh: cpack named no .deb" >&2; exit 1; }
echo "$deb"
