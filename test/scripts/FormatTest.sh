#!/bin/bash
# Fails, listing them, when C++ and CUDA sources differ from what clang-format makes of them
# with the project's .clang-format. Usage: FormatTest.sh PROJECT_DIR
# The version is pinned (clang-format-14, Debian's clang-format and clang in bookworm): other
# versions format some constructs differently. CLANG_FORMAT names another binary.
# Exit 77 (skipped) where clang-format or git is missing, or PROJECT_DIR is not a git checkout.
top=${1:?project directory}
cd "$top" || exit 1
format=${CLANG_FORMAT:-clang-format-14}
if ! command -v "$format" > /dev/null; then
    echo "skipped: $format not found (Debian package clang-format-14)"
    exit 77
fi
if ! command -v git > /dev/null || ! git rev-parse --is-inside-work-tree > /dev/null 2>&1; then
    echo "skipped: $top is not a git checkout"
    exit 77
fi

mapfile -t files < <(git ls-files -- 'src/*' 'applications/*' 'test/*' \
    | grep -E '\.(cpp|hpp|cu|cuh|h)$' | grep -vE '^test/fuzz/(corpus|regressions)/')
[ ${#files[@]} -gt 0 ] || { echo "FormatTest: no sources found under $top" >&2; exit 1; }
existing=()
for f in "${files[@]}"; do [ -f "$f" ] && existing+=("$f"); done
files=("${existing[@]}")
# A missing or broken .clang-format would otherwise pass as "nothing to change".
"$format" --style=file --assume-filename="$top/src/main.cpp" --dump-config > /dev/null \
    || { echo "FormatTest: $format cannot read $top/.clang-format" >&2; exit 1; }
[ -f "$top/.clang-format" ] || { echo "FormatTest: $top/.clang-format is missing" >&2; exit 1; }

# One run over all files; each place that would change is reported as FILE:LINE:COL: error.
mapfile -t differ < <("$format" --style=file --dry-run -Werror "${files[@]}" 2>&1 \
    | grep -E '^[^:]+:[0-9]+:[0-9]+: error' | cut -d: -f1 | uniq)
echo "$("$format" --version): ${#files[@]} files checked"
if [ ${#differ[@]} -gt 0 ]; then
    echo "${#differ[@]} files differ from $format's output (run: $format -i FILE):"
    printf '  %s\n' "${differ[@]}"
    exit 1
fi
echo "all files formatted"
