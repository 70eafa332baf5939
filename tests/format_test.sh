#!/usr/bin/env bash
# The tree is formatted by its .clang-format (Debian's clang-format); run
#   clang-format -i $(git ls-files '*.cpp' '*.hpp')
# to fix what this reports.
set -euo pipefail
cd "$1"
mapfile -t files < <(find core render server cli tests bench examples -name '*.cpp' -o -name '*.hpp' | sort)
clang-format --dry-run -Werror "${files[@]}"
echo "clang-format: ${#files[@]} files formatted"
