#!/usr/bin/env bash
# The floors of the house, checked on the includes: each module includes only the
# modules it may use (its floor and those below), and LibTorch only in learn/.
#   bash tests/layering.sh [SOURCE_DIR]
set -euo pipefail
root=${1:-$(dirname "$0")/..}
cd "$root"
declare -A allowed=(
  [util]="util"
  [config]="config util"
  [sim]="config sim util"
  [policy]="config sim policy util"
  [data]="config sim data util"
  [render]="config sim data render util"
  [eval]="config sim policy data render eval util"
  [replay]="config sim policy data render replay util"
  [env]="config sim policy data render eval env util"
  [learn]="config sim policy data render learn util"
  [guide]="config sim policy data render eval guide util"
  [serve]="config sim policy data render eval guide serve util"
)
status=0
for module in "${!allowed[@]}"; do
  for file in $(find "src/$module" "include/hns/$module" -name '*.cpp' -o -name '*.hpp' 2>/dev/null); do
    for used in $(grep -oE '#include "hns/[a-z_]+/' "$file" | sed -E 's|#include "hns/||; s|/||' | sort -u); do
      case " ${allowed[$module]} " in
        *" $used "*) ;;
        *) echo "layering: $file ($module) includes hns/$used/"; status=1 ;;
      esac
    done
    if [ "$module" != learn ] && grep -qE '#include <(torch|ATen|c10)/' "$file"; then
      echo "layering: $file ($module) includes LibTorch (only learn/ may)"; status=1
    fi
  done
done
[ $status = 0 ] && echo "layering: every module includes only the floors below it"
exit $status
