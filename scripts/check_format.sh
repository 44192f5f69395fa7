#!/usr/bin/env bash
# Fails, listing the files, when a tracked C++ source differs from what .clang-format makes of it
# (fix with: git ls-files '*.cpp' '*.h' | xargs clang-format -i).
set -euo pipefail
cd "$(dirname "$0")/.."
unformatted=()
while IFS= read -r file; do
  clang-format --dry-run -Werror "$file" >/dev/null 2>&1 || unformatted+=("$file")
done < <(git ls-files '*.cpp' '*.h')
if [ ${#unformatted[@]} -gt 0 ]; then
  echo "check_format: ${#unformatted[@]} files differ from .clang-format: ${unformatted[*]}" >&2
  exit 1
fi
echo "check_format: $(git ls-files '*.cpp' '*.h' | wc -l) files formatted"
