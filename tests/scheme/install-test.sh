#!/usr/bin/env bash
# tests/scheme/install-test.sh BUILD_DIR GUILE: the relocatable executable and modules.
#   1. cmake --install to a prefix: the installed evomotion runs a script from another
#      directory with its own modules, --help points at installed files, the man page is there,
#      and a plain guile on the installed modules loads the installed extension;
#   2. the prefix moved elsewhere still works;
#   3. a copied build tree (bin/, scheme/, lib/) runs, and a plain guile on the copy's modules
#      loads the copy's extension, not the original's;
#   4. an executable without modules says which directories it searched, status 70.
set -euo pipefail
build=$(cd "$1" && pwd)
guile=$2
tmp=$(mktemp -d "${TMPDIR:-/tmp}/evomotion-install-test.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
unset GUILE_LOAD_PATH EVOMOTION_EXTENSION
export GUILE_AUTO_COMPILE=0

# Never install outside the temporary prefix: an absolute EVO_INSTALL_*_DIR in the cache would
# put files into the system (this test may run as root).
if grep -Eq '^EVO_INSTALL_(SITE|EXTENSION)_DIR:PATH=/' "$build/CMakeCache.txt"; then
  fail "EVO_INSTALL_SITE_DIR or EVO_INSTALL_EXTENSION_DIR is absolute in $build/CMakeCache.txt; refusing to install"
fi
cmake --install "$build" --prefix "$tmp/prefix" > "$tmp/install.log" || fail "cmake --install: $(cat "$tmp/install.log")"
outside=$(grep -v "^$tmp/prefix/" "$build/install_manifest.txt" || true)
[ -z "$outside" ] || fail "cmake --install wrote outside the prefix: $outside"
mkdir "$tmp/elsewhere"
cd "$tmp/elsewhere"
printf '(display (genome->string (genome-simplify (string->genome "(+ 2 3)"))))\n' > script.scm
module_dir='(display (dirname (dirname (%search-load-path "evomotion/main.scm"))))'

check_executable() {  # EXE PREFIX-OR-TREE: runs a script, uses the modules under the tree
  local exe=$1 tree=$2
  [ "$("$exe" script.scm)" = 5 ] || fail "$exe script.scm did not print 5"
  local dir
  dir=$("$exe" -c "$module_dir")
  case "$dir" in "$tree"/*) ;; *) fail "$exe loaded its modules from $dir, not from under $tree" ;; esac
}
check_guile() {  # SITE-DIR EXTENSION: a plain guile on SITE-DIR dlopens EXTENSION
  local site=$1 extension=$2 maps
  maps=$("$guile" -L "$site" -c '(use-modules (evomotion) (ice-9 textual-ports))
    (genome-size (string->genome "(+ 1 2)"))
    (display (call-with-input-file "/proc/self/maps" get-string-all))')
  grep -qF "$extension" <<<"$maps" || fail "guile -L $site did not load $extension"
  if grep -F libguile-evomotion <<<"$maps" | grep -vqF "$extension"; then
    fail "guile -L $site also loaded another libguile-evomotion"
  fi
}

# 1. The installed tree.
p="$tmp/prefix"
check_executable "$p/bin/evomotion" "$p"
site=$(dirname "$(dirname "$(find "$p" -name main.scm -path '*evomotion/main.scm')")")
ext=$(find "$p" -name 'libguile-evomotion.so')
[ -n "$ext" ] || fail "no libguile-evomotion.so installed"
check_guile "$site" "$ext"
help=$("$p/bin/evomotion" --help)
tutorial=$(sed -n 's/^Tutorial: //p' <<<"$help")
[ -f "$tutorial" ] || fail "--help names the tutorial $tutorial, which is not installed"
case "$tutorial" in "$p"/*) ;; *) fail "--help's tutorial $tutorial is not the installed one" ;; esac
walk=$(grep -o "[^ ]*/walk.scm" <<<"$help" | head -1)
[ -f "$walk" ] || fail "--help names the example $walk, which is not installed"
man=$(find "$p" -name evomotion.1)
[ -n "$man" ] || fail "no man page installed"
if command -v man > /dev/null; then
  MANWIDTH=80 man -l "$man" 2> /dev/null | grep -q "evolve motion controllers" || fail "man -l $man does not render"
  MANPATH="$p/share/man" man -w evomotion > /dev/null 2>&1 || fail "man evomotion does not find the page under $p/share/man"
fi

# The data the docs and examples use is installed: the mocap clip and its limits, beside the
# DeepMimic files, found through evomotion-data-file; the installed gallery tasks replay their
# controllers (the hashes of tests/scheme/test-gallery.scm), and the installed stand.scm runs
# on its default figure, from a directory with no checkout near it.
for f in mocap/mocapbank-walk.bvh mocap/mocapbank-walk.limits mocap/mocapbank-walk-track.limits mocap/LICENSE \
         deepmimic/humanoid3d.txt deepmimic/LICENSE; do
  [ -f "$p/share/evomotion/$f" ] || fail "share/evomotion/$f is not installed"
done
examples=$(dirname "$walk")
replay() {  # EXE EXAMPLES NAME: prints the replay hash and exit of gallery/NAME.gp on its task
  "$1" -c "(load \"$2/gallery/$3-task.scm\")
    (define r (simulate (read-controller \"$2/gallery/$3.gp\") humanoid-$3-task))
    (format #t \"~a ~a~%\" (run-trajectory-hash r) (run-exit-reason r))"
}
got=$(replay "$p/bin/evomotion" "$examples" track 2>&1) || fail "the installed track-task.scm: $got"
[ "$got" = "16566213676410321765 completed" ] || fail "the installed track.gp replays as $got"
got=$(replay "$p/bin/evomotion" "$examples" stand 2>&1) || fail "the installed stand-task.scm: $got"
[ "$got" = "11208614369226663795 completed" ] || fail "the installed stand.gp replays as $got"
got=$("$p/bin/evomotion" "$examples/stand.scm" --pop 4 --generations 1 --max-steps 40 --threads 1 \
        --out "$tmp/elsewhere/stand" 2>&1) || fail "the installed stand.scm without --bvh: $got"
[ -f "$tmp/elsewhere/stand/best.gp" ] || fail "the installed stand.scm wrote no best.gp: $got"
grep -q "mocapbank-walk" "$tmp/elsewhere/stand/best.gp" || fail "stand.scm's default figure is not the mocap walk's"

# 2. The prefix, moved.
mv "$p" "$tmp/moved"
check_executable "$tmp/moved/bin/evomotion" "$tmp/moved"
got=$(replay "$tmp/moved/bin/evomotion" "${examples/$p/$tmp/moved}" track 2>&1) || fail "the moved track-task.scm: $got"
[ "$got" = "16566213676410321765 completed" ] || fail "the moved track.gp replays as $got"
check_guile "${site/$p/$tmp/moved}" "${ext/$p/$tmp/moved}"

# 3. A copied build tree.
c="$tmp/copy"
mkdir -p "$c/bin" "$c/lib"
cp "$build/bin/evomotion" "$c/bin/"
cp -r "$build/scheme" "$c/scheme"
cp "$build/lib/libguile-evomotion.so" "$c/lib/"
check_executable "$c/bin/evomotion" "$c"
"$c/bin/evomotion" --help > /dev/null || fail "the copied tree's --help fails"
check_guile "$c/scheme" "$c/lib/libguile-evomotion.so"

# 4. No modules anywhere near the executable.
mkdir -p "$tmp/lonely/bin"
cp "$build/bin/evomotion" "$tmp/lonely/bin/"
set +e
msg=$("$tmp/lonely/bin/evomotion" --help 2>&1)
status=$?
set -e
[ "$status" = 70 ] || fail "an executable without modules exited $status, not 70"
grep -q "cannot find the (evomotion) Scheme modules" <<<"$msg" || fail "no clear message: $msg"
grep -qF "$tmp/lonely/bin/../scheme" <<<"$msg" || fail "the message does not list the directories searched: $msg"
echo "install test: passed"
