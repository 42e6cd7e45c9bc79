#!/usr/bin/env bash
# README's section "The thesis's question, answered on this machine", made from a committed
# `bench --budget --json` file: the machine, date, commit, load and command from the JSON, the
# answer (one sentence per budget) and the tables as `twintrace merge JSON` prints them.
# --write replaces the section in README between the "budget-answer" markers; --check (the
# readme_budget CTest case) fails, showing the difference, when the section and the JSON disagree.
#   tools/budget_readme.sh [--write|--check] TWINTRACE [JSON [README]]
#   (default JSON reference/budget/budget.json, README README.md)
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
mode=print
case "${1:-}" in --write) mode=write; shift ;; --check) mode=check; shift ;; esac
if [ $# -lt 1 ]; then sed -n '2,9p' "$0" >&2; exit 64; fi
tt=$1
json=${2:-$src/reference/budget/budget.json}
readme=${3:-$src/README.md}
tmp=$(mktemp -d /tmp/tt_budget_readme.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
"$tt" merge "$json" >"$tmp/tables.txt"
python3 - "$json" "$tmp/tables.txt" "$(realpath --relative-to="$src" "$json")" >"$tmp/section.md" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
tables = open(sys.argv[2]).read().rstrip("\n").split("\n")
m = d["machine"]
load = next(l for l in tables if l.startswith("bench --budget:")).split("; ")
load = next(p for p in load if p.startswith("idle") or p.startswith("LOADED"))
print(f"Measured {m['date'][:10]} on {m['cpu']} (`-march={m['march']}`, {m['cores']} cores, "
      f"{m['threads']} render threads), commit {m['commit']}, {load}; "
      f"{d['runs']} timed frames after {d['warmup']} warm-up per configuration, interleaved, medians; "
      f"{d['seconds'] / 60:.0f} minutes{'' if d['complete'] else ', a PARTIAL run: ' + d['stop_reason']}. "
      f"Made by `tools/budget_readme.sh` from [`{sys.argv[3]}`]({sys.argv[3]}), which this command wrote:")
print()
print("```sh")
print(d["command"])
print("```")
print()
answer = [l for l in tables if l.startswith("At ")]
print("**The answer.** " + " ".join(answer))
print()
print("```text")
print("\n".join(l.rstrip() for l in tables if not l.startswith("At ") and not l.startswith("the answer (")).rstrip("\n"))
print("```")
PY
begin="<!-- budget-answer: made by tools/budget_readme.sh --write; the readme_budget test checks it -->"
end="<!-- /budget-answer -->"
if [ "$mode" = print ]; then cat "$tmp/section.md"; exit 0; fi
python3 - "$readme" "$tmp/section.md" "$begin" "$end" "$mode" <<'PY'
import difflib, os, sys
path, section, begin, end, mode = sys.argv[1], open(sys.argv[2]).read(), sys.argv[3] + "\n", sys.argv[4] + "\n", sys.argv[5]
text = open(path).read()
if begin not in text or end not in text:
    sys.exit(f"{path}: no budget-answer markers ({begin.strip()})")
head, rest = text.split(begin, 1)
old, tail = rest.split(end, 1)
if mode == "check":
    if old == section:
        print(f"{path}: the budget section matches its JSON")
        sys.exit(0)
    sys.stdout.writelines(difflib.unified_diff(old.splitlines(True), section.splitlines(True), "README", "from the JSON"))
    sys.exit(f"{path}: the budget section differs from what tools/budget_readme.sh makes of its JSON; run it with --write")
open(path + ".tmp", "w").write(head + begin + section + end + tail)
os.replace(path + ".tmp", path)
print(f"{path}: budget section written")
PY
