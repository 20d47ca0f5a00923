#!/usr/bin/env bash
# clang-tidy over the flight code and its Linux board (ctest style.clang_tidy): the checks of
# .clang-tidy at the root, on every source of firmware/, hal/ and boards/linux that the build
# compiles, and the project headers they include (.clang-tidy's HeaderFilterRegex).
#   tools/tidy.sh [BUILD_DIR]     (default build/host-release; after the build, whose generated
#                                  headers the sources include)
# Fails on any finding, naming each once as FILE:LINE: CHECK: what it says (a header included by
# several sources is reported once). Debian 12's clang-tidy 14 (apt-get install clang-tidy);
# CLANG_TIDY picks another binary, WINDHOVER_TIDY_JOBS the number of parallel runs (default 2).
# Without clang-tidy it exits 77 (ctest: skipped), except under CI=true, where it fails.
set -u -o pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build=${1:-$root/build/host-release}
build=$(cd "$build" 2>/dev/null && pwd) || { echo "tidy.sh: no build folder '${1:-build/host-release}' (build the host-release preset first)" >&2; exit 2; }
jobs=${WINDHOVER_TIDY_JOBS:-2}
[[ $jobs =~ ^[1-9][0-9]*$ ]] || { echo "tidy.sh: WINDHOVER_TIDY_JOBS='$jobs' is not a number of jobs (1 or more)" >&2; exit 2; }
folders=(firmware hal boards/linux)

clang_tidy=${CLANG_TIDY:-clang-tidy}
if ! command -v "$clang_tidy" >/dev/null 2>&1; then
  echo "tidy.sh: $clang_tidy not found; install it with: sudo apt-get install -y clang-tidy" >&2
  echo "  (tools/deps.sh tests installs it with the rest of the test suite's packages)" >&2
  if [ "${CI:-}" != true ]; then
    echo "SKIPPED: the clang-tidy check needs clang-tidy (under CI=true this fails)"
    exit 77
  fi
  exit 1
fi
db="$build/compile_commands.json"
[ -f "$db" ] || { echo "tidy.sh: no $db: configure the build with -DCMAKE_EXPORT_COMPILE_COMMANDS=ON (the top CMakeLists.txt sets it)" >&2; exit 2; }

# The sources of those folders that this build compiles: clang-tidy needs each one's flags.
mapfile -t compiled < <(sed -n 's/^ *"file": "\(.*\)",\{0,1\}$/\1/p' "$db" | LC_ALL=C sort -u)
sources=() not_built=()
while IFS= read -r -d '' f; do
  if printf '%s\n' "${compiled[@]}" | grep -qxF "$f"; then sources+=("$f"); else not_built+=("${f#"$root"/}"); fi
done < <(cd "$root" && find "${folders[@]/#/$root/}" -name '*.cpp' -print0 | LC_ALL=C sort -z)
((${#sources[@]})) || { echo "tidy.sh: $db compiles no source of ${folders[*]} (a build of another tree?)" >&2; exit 2; }
((${#not_built[@]})) && echo "not compiled by this build, so not checked: ${not_built[*]}"

tmp=$(mktemp -d "${TMPDIR:-/tmp}/windhover-tidy.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
start=$SECONDS
# One log per source (parallel runs would interleave their lines on one stream), and its status.
printf '%s\0' "${sources[@]}" | xargs -0 -P "$jobs" -I{} bash -c '
  log="$1/$(printf %s "$4" | tr / _)"
  "$2" -p "$3" --quiet "$4" >"$log.log" 2>&1
  echo $? >"$log.status"' _ "$tmp" "$clang_tidy" "$build" {}
elapsed=$((SECONDS - start))

failed=()
for f in "${sources[@]}"; do
  log="$tmp/$(printf %s "$f" | tr / _)"
  [ "$(cat "$log.status" 2>/dev/null)" = 0 ] || failed+=("$f")
done
# "FILE:LINE:COL: warning: TEXT [CHECK]" -> "FILE:LINE: CHECK: TEXT", relative to the root, once each.
mapfile -t findings < <(cat "$tmp"/*.log |
  sed -n 's/^\(\/[^:]*\):\([0-9]*\):[0-9]*: \(warning\|error\): \(.*\) \[\([^]]*\)\]$/\1:\2: \5: \4/p' |
  sed "s|^$root/||" | LC_ALL=C sort -u | LC_ALL=C sort -s -t: -k1,1 -k2,2n)
version=$("$clang_tidy" --version | sed -n 's/.*LLVM version \([0-9.]*\).*/\1/p')
if ((${#findings[@]})); then
  echo "clang-tidy $version: ${#findings[@]} findings in ${folders[*]} (checks: .clang-tidy):"
  printf '  %s\n' "${findings[@]}"
  echo "By check:"
  printf '%s\n' "${findings[@]}" | awk -F': ' '{print $2}' | sort | uniq -c | sort -rn | sed 's/^/  /'
  echo "Fix each where it is real (\"$clang_tidy -p $build FILE\" shows the context); a check that is noise for"
  echo "this code goes off in .clang-tidy with a one-line comment why."
  exit 1
fi
if ((${#failed[@]})); then
  echo "clang-tidy $version could not check ${#failed[@]} sources (a compile error, or a generated header the build has not written yet):"
  for f in "${failed[@]}"; do
    echo "== ${f#"$root"/}"
    head -20 "$tmp/$(printf %s "$f" | tr / _).log"
  done
  exit 1
fi
echo "clang-tidy $version: no findings in ${#sources[@]} sources of ${folders[*]} and the headers they include ($elapsed s, $jobs jobs)"
