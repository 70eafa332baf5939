#!/usr/bin/env bash
# docs/architecture.md names every source file of core/, render/, server/, cli/ and shaders/
# (as `name.ext` or `name.{hpp,cpp}`), so the map a newcomer reads is the tree that exists.
# Usage: architecture_test.sh SOURCE_DIR
set -euo pipefail
cd "$1"
doc=docs/architecture.md
missing=()
while read -r f; do
  base=$(basename "$f")
  stem=${base%.*} ext=${base##*.}
  grep -Eq "\`([a-z_]+/)?${stem}\.(${ext}|\{[a-z,]*${ext}[a-z,]*\})\`|\`${stem}\.\{[a-z,]*\b${ext}\b" "$doc" ||
    grep -Fq "\`$base\`" "$doc" || grep -Fq "\`${f#*/}\`" "$doc" || missing+=("$f")
done < <(git ls-files core render server cli shaders | grep -Ev '(CMakeLists\.txt|\.md|\.png)$')
if ((${#missing[@]})); then
  echo "FAIL: $doc does not name: ${missing[*]}"
  exit 1
fi
echo "architecture: every source file is named in $doc"
