#!/usr/bin/env bash
# CTest `version_commit`: cmake/git_commit.cmake (what `twintrace --version` and the bench JSON
# show as the commit) names HEAD at build time, rewrites its header only when HEAD moved, and
# works without git: from a `git archive` tarball (cmake/commit.txt, export-subst) or "unknown".
#   tools/test_version.sh
set -euo pipefail
SRC=$(cd "$(dirname "$0")/.." && pwd)
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
GIT=$(command -v git)
g() { git -C "$T/repo" -c user.name=t -c user.email=t@example.invalid "$@"; }
run() { cmake -DSRC="$1" -DOUT="$T/git_commit.h" ${2:+-DGIT=$2} -P "$SRC/cmake/git_commit.cmake"; }
shown() { sed -n 's/^#define TT_GIT_COMMIT "\(.*\)"$/\1/p' "$T/git_commit.h"; }
fail() { echo "FAIL: $*" >&2; exit 1; }

mkdir -p "$T/repo/cmake"
cp "$SRC/cmake/commit.txt" "$SRC/.gitattributes" "$T/repo/" 2>/dev/null || true
mv "$T/repo/commit.txt" "$T/repo/cmake/commit.txt"
g init -q
g add -A && g commit -qm one
run "$T/repo" "$GIT"
[ "$(shown)" = "$(g rev-parse --short HEAD)" ] || fail "first commit: got '$(shown)'"
before=$(stat -c %y "$T/git_commit.h")
run "$T/repo" "$GIT"
[ "$(stat -c %y "$T/git_commit.h")" = "$before" ] || fail "header rewritten though HEAD did not move"
echo x >"$T/repo/x" && g add x && g commit -qm two
run "$T/repo" "$GIT"
[ "$(shown)" = "$(g rev-parse --short HEAD)" ] || fail "second commit: got '$(shown)'"
echo "HEAD moves: $(shown), header rewritten only then"

# A tarball made by git archive: no repository, the commit substituted into cmake/commit.txt.
mkdir "$T/tar"
g archive HEAD | tar -x -C "$T/tar"
run "$T/tar" "$GIT"
[ "$(shown)" = "$(g rev-parse --short HEAD)" ] || fail "tarball with git on PATH: got '$(shown)'"
run "$T/tar" ""
[ "$(shown)" = "$(g rev-parse --short HEAD)" ] || fail "tarball without git: got '$(shown)'"
echo "git archive tarball: $(shown)"
# A copy without repository and without substitution: unknown.
mkdir -p "$T/plain/cmake" && printf '$Format:%%h$\n' >"$T/plain/cmake/commit.txt"
run "$T/plain" "$GIT"
[ "$(shown)" = unknown ] || fail "plain copy: got '$(shown)'"
echo "plain copy: unknown"
