#!/usr/bin/env bash
# The plugin SDK as a stranger uses it: installs a build to a temporary prefix, builds
# examples/grid_backend as a separate CMake project against it (find_package(twintrace)), and
# runs the installed twintrace with the plugin: check-backend passes, render equals the built-in
# backend's image bit for bit, regress passes, and bench, bench --scale, bench --budget and
# view --compare take it. Then the planted bug (-DGRID_PLANTED_BUG=ON) must
# fail check-backend with a differing ray, and broken plugins (no entry point, another ABI, a
# create that fails, a constructor that throws) must end in exit 4 naming the file, never a crash.
#   tools/test_plugin.sh BUILD_DIR
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:?usage: test_plugin.sh BUILD_DIR}" && pwd)
tmp=$(mktemp -d /tmp/tt_plugin.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
prefix="$tmp/prefix"
tt="$prefix/bin/twintrace"
fail() { echo "test_plugin: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$prefix" >/dev/null
for f in include/twintrace/plugin.h include/twintrace/backend.hpp lib/cmake/twintrace/twintraceConfig.cmake \
         lib/cmake/twintrace/twintraceConfigVersion.cmake; do
  [ -e "$prefix/$f" ] || fail "$f is not installed"
done

# The example, as its README builds it (a copy: nothing of the source tree in reach).
cp -r "$src/examples/grid_backend" "$tmp/grid_src"
build_grid() {  # build_grid DIR [cmake args]
  local dir=$1; shift
  cmake -S "$tmp/grid_src" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" "$@" >/dev/null
  cmake --build "$dir" >/dev/null
}
build_grid "$tmp/grid"
grid="$tmp/grid/libtwintrace_backend_grid.so"
[ -f "$grid" ] || fail "the example built no $grid"

mkdir "$tmp/run" && cd "$tmp/run"
"$tt" check-backend "$grid" >check.txt || { cat check.txt; fail "check-backend failed on the grid"; }
tail -1 check.txt

# The same image as the default backend, bit for bit; regress against the reference images.
scene="$prefix/share/twintrace/scenes/scene3.xml"
"$tt" render "$scene" --backend "plugin:$grid" -o grid.png
"$tt" render "$scene" -o thesis.png
cmp -s grid.png thesis.png || fail "the grid's scene3 differs from the default backend's"
"$tt" regress --quiet --backend "plugin:$grid" >regress.txt || { cat regress.txt; fail "regress failed on the grid"; }
tail -1 regress.txt
# Found by name in $TWINTRACE_PLUGIN_PATH, and accepted where backends are named.
TWINTRACE_PLUGIN_PATH="$tmp/grid" "$tt" render "$scene" --backend grid --width 32 --height 24 -o byname.png
"$tt" bench "$scene" --backends "plugin:$grid" --presets none --runs 1 --warmup 0 --no-flip --width 32 --height 24 -q >bench.txt
"$tt" bench --scale 200 --backends "plugin:$grid" --runs 1 --warmup 0 -q >scale.txt
"$tt" bench --budget 1000 "$prefix/share/twintrace/scenes/scene3_config.xml" --backends "plugin:$grid" \
  --resolutions 32x24 --spheres 100 --runs 1 --warmup 0 --no-flip -q --json budget.json >budget.txt
grep -q 'libtwintrace_backend_grid.so' budget.json || fail "bench --budget measured no grid"
# view --compare with the plugin as A: what it shows as A is the built-in's image, bit for bit.
"$tt" view "$scene" --backend "plugin:$grid" --compare thesis --headless --frames 2 --view a \
  --screenshot view_a.png >/dev/null
cmp -s view_a.png thesis.png || fail "view --compare's grid image differs from the default backend's"

# The planted bug: the DDA skips a cell; check-backend must fail and show a differing ray.
build_grid "$tmp/grid_bug" -DGRID_PLANTED_BUG=ON
rc=0
"$tt" check-backend "$tmp/grid_bug/libtwintrace_backend_grid.so" >bug.txt || rc=$?
[ "$rc" = 1 ] || { cat bug.txt; fail "check-backend exited $rc on the planted bug, not 1"; }
grep -q '^FAIL closest' bug.txt || fail "no failing closest-hit case for the planted bug"
grep -q 'first: org (.*) dir (.*): got .*, expected ' bug.txt || fail "no differing ray printed"
grep -m2 -A1 '^FAIL' bug.txt

# Broken plugins: exit 4 and a message naming the file.
cat >noentry.c <<'C'
int not_the_entry(void) { return 1; }
C
cat >wrongabi.c <<'C'
#include <twintrace/plugin.h>
static tt_backend_api api = {TT_PLUGIN_ABI + 41, sizeof(tt_backend_api), "wrongabi", "", 0, 0, 0, 0, 0, 0, 0};
const tt_backend_api* twintrace_backend(void) { return &api; }
C
cat >failing.c <<'C'
#include <stdio.h>
#include <twintrace/plugin.h>
static void* create(const tt_scene* s, char* error, size_t size) {
  (void)s;
  snprintf(error, size, "the failing plugin builds nothing");
  return NULL;
}
static int intersect(const void* b, const tt_ray* r, tt_hit* h) { (void)b, (void)r, (void)h; return 0; }
static int occluded(const void* b, const tt_ray* r) { (void)b, (void)r; return 0; }
static tt_backend_api api = {TT_PLUGIN_ABI, sizeof(tt_backend_api), "failing", "", 0, create, 0, intersect, occluded, 0, 0};
const tt_backend_api* twintrace_backend(void) { return &api; }
C
cat >throwing.cpp <<'C'
#include <stdexcept>
#include <twintrace/backend.hpp>
struct Throwing final : twintrace::Backend {
  explicit Throwing(const tt_scene& s) : Backend(s) { throw std::runtime_error("the throwing plugin refuses"); }
  bool intersect(const tt_ray&, tt_hit&) const override { return false; }
  bool occluded(const tt_ray&) const override { return false; }
};
TWINTRACE_BACKEND(Throwing, "throwing", "throws in its constructor")
C
for c in noentry.c wrongabi.c failing.c; do cc -shared -fPIC -I"$prefix/include" -o "${c%.c}.so" "$c"; done
c++ -std=c++17 -shared -fPIC -I"$prefix/include" -o throwing.so throwing.cpp
expect_bad() {  # expect_bad PLUGIN TEXT: exit 4, the file and TEXT in the message
  local so="$PWD/$1" out rc=0
  out=$("$tt" check-backend "$so" 2>&1) || rc=$?
  [ "$rc" = 4 ] || fail "check-backend $1 exited $rc, not 4: $out"
  grep -qF "$so" <<<"$out" || fail "check-backend $1: the message does not name the file: $out"
  grep -qF "$2" <<<"$out" || fail "check-backend $1: no '$2' in: $out"
  rc=0
  out=$("$tt" render "$scene" --width 16 --height 16 --backend "plugin:$so" -o bad.png 2>&1) || rc=$?
  [ "$rc" = 4 ] || fail "render --backend plugin:$1 exited $rc, not 4: $out"
  echo "$out"
}
expect_bad noentry.so "no entry point"
expect_bad wrongabi.so "built for plugin ABI 42"
expect_bad failing.so "the failing plugin builds nothing"
expect_bad throwing.so "the throwing plugin refuses"
echo "test_plugin: ok"
