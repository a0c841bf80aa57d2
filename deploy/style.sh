#!/usr/bin/env bash
# Style by machine (docs/CONTRIBUTING.md, "Style"), run by deploy/test.sh after the build:
#   1. clang-format (the root .clang-format) must leave every tracked C++ file unchanged;
#   2. clang-tidy (the root .clang-tidy, warnings are errors) over the C++ files changed since the
#      commit named in .ci/style-base (the head of the last change that passed this check); a
#      changed header is checked through a translation unit that includes it.
# usage: deploy/style.sh [BUILD_DIR] [--all]   BUILD_DIR holds compile_commands.json
#                                               (default build/release); --all: tidy every file.
# Exit 0 when clean; 1 with the offending files and diagnostics otherwise; 2 on a usage error.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
build=build/release
all=0
for a in "$@"; do
  case $a in
    --all) all=1 ;;
    -h|--help) sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "style: unknown option $a (try --help)" >&2; exit 2 ;;
    *) build=$a ;;
  esac
done
db="$build/compile_commands.json"
[ -f "$db" ] || { echo "style: $db not found: configure first (cmake --preset release)" >&2; exit 2; }

mapfile -t tracked < <(git ls-files '*.cpp' '*.hpp' '*.h' '*.cc')
echo "style: clang-format over ${#tracked[@]} files"
if ! unformatted=$(printf '%s\n' "${tracked[@]}" | xargs clang-format --dry-run --Werror 2>&1); then
  echo "$unformatted" | grep -E '^[^ ].*: error:' | sed 's/:[0-9]*:[0-9]*: error:.*//' | sort -u |
    sed 's/^/style: not formatted: /' >&2
  echo "style: run 'git clang-format' (changed lines) or 'clang-format -i FILE'" >&2
  exit 1
fi

# The translation units clang-tidy can check: the sources in the compile database.
mapfile -t units < <(sed -n 's/^ *"file": "\(.*\)",\{0,1\}$/\1/p' "$db" | sed "s|^$root/||" | grep -v '^build/' | sort -u)
if [ "$all" -eq 1 ]; then
  changed=("${tracked[@]}")
else
  base=$(tr -d '[:space:]' < .ci/style-base)
  git cat-file -e "$base^{commit}" 2>/dev/null || { echo "style: .ci/style-base names $base, not a commit here" >&2; exit 2; }
  mapfile -t changed < <(git diff --name-only --diff-filter=AMR "$base" HEAD -- '*.cpp' '*.hpp' '*.h' '*.cc')
fi
declare -A pick=()
for f in "${changed[@]}"; do
  if printf '%s\n' "${units[@]}" | grep -qxF "$f"; then pick[$f]=1; continue; fi
  case $f in *.hpp|*.h)
    # A header: its own source if it has one, else the first unit that includes it.
    stem=$(basename "${f%.*}")
    u=$(printf '%s\n' "${units[@]}" | grep -m1 "/$stem\.cpp$" || true)
    [ -n "$u" ] || u=$(printf '%s\n' "${units[@]}" | xargs grep -l -m1 -F "$(basename "$f")\"" 2>/dev/null | head -1 || true)
    [ -n "$u" ] && pick[$u]=1 ;;
  esac
done
n=${#pick[@]}
if [ "$n" -eq 0 ]; then echo "style: clang-tidy: no changed C++ files since .ci/style-base"; exit 0; fi
echo "style: clang-tidy over $n translation units (changed since $(tr -d '[:space:]' < .ci/style-base | cut -c1-10))"
filter="^$root/[a-z_0-9]+/((include|src|shell)/|[a-z_0-9]+\.(hpp|h)$)"
log=$(mktemp)
trap 'rm -f "$log"' EXIT
if ! printf '%s\n' "${!pick[@]}" | sort | xargs -P2 -n4 clang-tidy -p "$build" --quiet --header-filter="$filter" > "$log" 2>&1; then
  grep -E 'warning:|error:' "$log" | sort -u >&2
  echo "style: clang-tidy found the problems above (.clang-tidy lists the checks)" >&2
  exit 1
fi
echo "style: clean"
