#!/usr/bin/env bash
# Every `hns` command in a fenced block of README.md and docs/*.md parses as written
# (hns --parse-only: flags, values and required options, nothing run).
#   bash tests/cli/doc_commands_test.sh HNS_BINARY SOURCE_DIR
set -uo pipefail
hns=$(realpath "$1")
cd "$2"
checked=0 failed=0
for page in README.md docs/*.md; do
  # Lines of fenced sh blocks that start with `hns ` (comments after # dropped).
  while IFS= read -r line; do
    command=${line%%  #*}
    read -ra words <<< "${command#hns }"
    if ! err=$("$hns" --parse-only "${words[@]}" 2>&1); then
      echo "doc_commands: $page: $command"
      echo "  $err"
      failed=$((failed + 1))
    fi
    checked=$((checked + 1))
  done < <(awk '/^```(sh|bash)?$/ { inside = !inside; next } inside && /^hns / { print }' "$page")
done
echo "doc_commands: $checked commands checked, $failed do not parse"
[ "$checked" -gt 20 ] && [ "$failed" -eq 0 ]
