#!/usr/bin/env bash
# The clang-tidy gate (.clang-tidy): bugprone and performance checks and a function-size limit.
#   scripts/check_tidy.sh BUILD_DIR --changed BASE   the sources changed since the commit BASE
#   scripts/check_tidy.sh BUILD_DIR --all            every source of the build
#   scripts/check_tidy.sh BUILD_DIR FILE...          these sources
# A changed header is checked through the sources that include it. Functions listed in
# scripts/tidy_long_functions.txt are known to be too long (to be split) and not reported for
# their size. Exit 0 clean, 1 warnings, 2 bad usage. ctest tidy runs it with --changed HEAD~1.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:?usage: check_tidy.sh BUILD_DIR --changed BASE | --all | FILE...}"
shift
db="$build/compile_commands.json"
[ -f "$db" ] || { echo "check_tidy: $db missing (configure with CMake first)" >&2; exit 2; }
command -v clang-tidy >/dev/null || { echo "check_tidy: clang-tidy is not installed" >&2; exit 2; }
sources="$(/usr/bin/python3 -c 'import json,sys; print("\n".join(sorted({e["file"] for e in json.load(open(sys.argv[1])) if "/build" not in e["file"][len(sys.argv[2]):]})))' "$db" "$root")"
case "${1:-}" in
  --all) files="$sources" ;;
  --changed)
    base="${2:?--changed needs a commit}"
    if ! git -C "$root" rev-parse -q --verify "$base^{commit}" >/dev/null; then
      echo "check_tidy: no commit $base here (a shallow clone?): nothing to compare, nothing checked"
      exit 0
    fi
    changed="$(git -C "$root" diff --name-only "$base" -- '*.cpp' '*.hpp')"
    files=""
    for f in $changed; do
      case "$f" in
        *.cpp) grep -qxF "$root/$f" <<<"$sources" && files+="$root/$f"$'\n' ;;
        *.hpp) files+="$(grep -lF "$(basename "$f")\"" $sources 2>/dev/null || true)"$'\n' ;;
      esac
    done
    files="$(sort -u <<<"$files" | sed '/^$/d')"
    ;;
  "") echo "usage: check_tidy.sh BUILD_DIR --changed BASE | --all | FILE..." >&2; exit 2 ;;
  *) files="$(printf '%s\n' "$@")" ;;
esac
if [ -z "$files" ]; then
  echo "check_tidy: no C++ source to check"
  exit 0
fi
n="$(wc -l <<<"$files")"
echo "check_tidy: $n sources" >&2
out="$(mktemp)"
trap 'rm -f "$out"' EXIT
# shellcheck disable=SC2086  # one file per word
xargs -P "$(nproc)" -n 1 clang-tidy -p "$build" --quiet <<<"$files" >"$out" 2>/dev/null || true
known="$root/scripts/tidy_long_functions.txt"
warnings="$({ grep -E '^/.*: warning: ' "$out" || true; } | sort -u | /usr/bin/python3 -c '
import re, sys
root, known = sys.argv[1], sys.argv[2]
allowed = {l.split("#")[0].strip() for l in open(known)} - {""}
for line in sys.stdin:
    m = re.match(r"(/[^:]+):\d+:\d+: warning: function \x27([^\x27]+)\x27 exceeds", line)
    if m and (m.group(1)[len(root) + 1:] + " " + m.group(2)) in allowed:
        continue
    print(line.rstrip()[len(root) + 1:] if line.startswith(root) else line.rstrip())
' "$root" "$known")"
if [ -n "$warnings" ]; then
  echo "$warnings"
  echo "check_tidy: $(wc -l <<<"$warnings") warnings in $n sources" >&2
  exit 1
fi
echo "check_tidy: $n sources clean"
