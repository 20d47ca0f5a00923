#!/usr/bin/env bash
# The project's C++ style is clang-format's, configured by .clang-format at the root; this formats
# the tree with it, or checks it (ctest style.clang_format).
#   tools/format.sh            format in place every *.hpp, *.cpp and *.h under firmware/, hal/,
#                              boards/, sil/, tools/ and tests/
#   tools/format.sh --check    change nothing: name each file clang-format would change (exit 1 if
#                              any, with the command that fixes them)
#   tools/format.sh --list     print the files the two look at, one a line
# The tree is formatted with Debian 12's clang-format 14 (apt-get install clang-format): another
# version may wrap a few lines differently. CLANG_FORMAT picks another binary.
# Without clang-format, --check exits 77 (ctest: skipped), except under CI=true, where it fails.
# No generated file is in these folders (the build writes them under build/), and the DSDL
# definitions (firmware/protocol/dsdl) and the tests' data files are not C++, so none is touched.
set -u -o pipefail
cd "$(dirname "$0")/.."
mode=${1:-format}
case "$mode" in
  format | --check | --list) ;;
  *) echo "format.sh: unknown option '$mode' (use no option to format, --check or --list)" >&2; exit 2 ;;
esac

folders=(firmware hal boards sil tools tests)
# Sorted, so that the list and the messages are the same on every machine.
mapfile -d '' files < <(find "${folders[@]}" -type f \( -name '*.hpp' -o -name '*.cpp' -o -name '*.h' \) -print0 |
                        LC_ALL=C sort -z)
if [ "$mode" = --list ]; then
  printf '%s\n' "${files[@]}"
  exit 0
fi
((${#files[@]})) || { echo "format.sh: no C++ sources under ${folders[*]} in $PWD" >&2; exit 2; }

clang_format=${CLANG_FORMAT:-clang-format}
if ! command -v "$clang_format" >/dev/null 2>&1; then
  echo "format.sh: $clang_format not found; install it with: sudo apt-get install -y clang-format" >&2
  echo "  (tools/deps.sh tests installs it with the rest of the test suite's packages)" >&2
  if [ "$mode" = --check ] && [ "${CI:-}" != true ]; then
    echo "SKIPPED: the format check needs clang-format (under CI=true this fails)"
    exit 77
  fi
  exit 1
fi

if [ "$mode" = format ]; then
  printf '%s\0' "${files[@]}" | xargs -0 "$clang_format" -i --style=file
  exit $?
fi

# --dry-run --Werror prints "FILE:LINE:COL: error: code should be clang-formatted" for every
# change it would make and exits non-zero; only the file names are wanted here.
out=$(printf '%s\0' "${files[@]}" | xargs -0 "$clang_format" --dry-run --Werror --style=file 2>&1)
status=$?
mapfile -t bad < <(printf '%s\n' "$out" | sed -n 's/^\([^:]*\):[0-9]*:[0-9]*: error: code should be clang-formatted.*/\1/p' |
                   LC_ALL=C sort | uniq -c | awk '{print $2 " (" $1 " places)"}')
version=$("$clang_format" --version)
if ((${#bad[@]})); then
  echo "${#bad[@]} of ${#files[@]} C++ files are not formatted as .clang-format says ($version):"
  printf '  %s\n' "${bad[@]}"
  echo "Format them with: tools/format.sh   (clang-format -i on every file above; then review and commit)"
  exit 1
fi
if [ $status -ne 0 ]; then
  echo "format.sh: $clang_format failed ($version):"
  printf '%s\n' "$out"
  exit 1
fi
echo "${#files[@]} C++ files under ${folders[*]} are formatted as .clang-format says ($version)"
