# shellcheck shell=bash disable=SC2154
# isolated CMD ARGS... (sourced by the install tests; needs BUILD, SRC and cwd set): CMD run in
# $cwd with the build tree $BUILD and the source tree $SRC hidden, each under an empty tmpfs
# mounted in a private mount namespace of CMD's own, as on a machine without the checkout. Any
# file the program still took from the checkout is missing there, so the step that needs it
# fails. Exit 97 when the trees cannot be hidden.
# Root may mount in a new mount namespace; anyone else gets one inside a user namespace.
isolated_unshare_args=(--mount --propagation private)
[ "$(id -u)" -eq 0 ] || isolated_unshare_args=(--user --map-root-user "${isolated_unshare_args[@]}")

isolated() {
  unshare "${isolated_unshare_args[@]}" -- /bin/sh -c '
    build="$1" src="$2" cwd="$3"; shift 3
    mount -t tmpfs tandem-hidden "$build" && mount -t tmpfs tandem-hidden "$src" || exit 97
    if [ -e "$src/idl/topics.json" ] || [ -e "$build/CMakeCache.txt" ]; then echo "the checkout is still visible" >&2; exit 97; fi
    cd "$cwd" && exec "$@"' sh "$BUILD" "$SRC" "$cwd" "$@"
}
