#!/usr/bin/env bash
# Fails if any C/C++ file tracked by git differs from what clang-format-14 makes of it with the
# repository's .clang-format. Fix with: git ls-files '*.[ch]pp' '*.[ch]' | xargs clang-format-14 -i
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t files < <(git ls-files '*.hpp' '*.cpp' '*.h' '*.c')
if ! clang-format-14 --dry-run --Werror "${files[@]}"; then
  echo "check-format: the files above are not formatted; run clang-format-14 -i on them" >&2
  exit 1
fi
echo "check-format: ${#files[@]} files formatted"
