#!/usr/bin/env bash
# The ThreadSanitizer job: builds the `tsan` preset (the libraries and one test binary,
# test_threads: every preset of tools/presets.txt on every backend at 1, 2 and 8 threads, the
# images compared bit for bit) and runs it. Any ThreadSanitizer report fails the job.
#   tools/test_tsan.sh
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=${JOBS:-2}
cmake --preset tsan >/dev/null
cmake --build --preset tsan -j "$JOBS" --target test_threads
log=$(mktemp /tmp/tt_tsan.XXXXXX)
trap 'rm -f "$log"' EXIT
export TSAN_OPTIONS="halt_on_error=0 exitcode=66 second_deadlock_stack=1 suppressions=$PWD/tools/tsan.supp"
status=0
build/tsan/tests/test_threads --gtest_brief=1 >"$log" 2>&1 || status=$?
reports=$(grep -c "WARNING: ThreadSanitizer" "$log" || true)
tail -n 5 "$log"
echo "test_tsan: exit $status, ThreadSanitizer reports: $reports"
if [ "$status" -ne 0 ] || [ "$reports" -ne 0 ]; then
  grep -A 30 "WARNING: ThreadSanitizer" "$log" | head -n 200 >&2 || true
  exit 1
fi
