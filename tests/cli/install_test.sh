#!/usr/bin/env bash
# cmake --install into a scratch prefix gives a working hns and (when built) an
# importable Python package: the README's install route.
set -euo pipefail
build=$1
python=${2:-}
prefix=$(mktemp -d /tmp/hns_install.XXXXXX)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" >/dev/null
version=$("$prefix/bin/hns" --version)
[[ $version == "hns "* ]] || { echo "installed hns --version printed: $version"; exit 1; }
[[ $("$prefix/bin/hns" config observation.size=64) == *"size: 64"* ]]
if [[ -n $python ]]; then
  site=$(find "$prefix" -type d -name dist-packages | head -1)
  [[ -n $site ]] || { echo "no Python package installed under $prefix"; exit 1; }
  cd "$prefix"  # not the source tree
  PYTHONPATH=$site "$python" -c "import hns, sys; env = hns.ParallelEnv(setting='2v1', overrides={'observation.size': 32}); obs, _ = env.reset(); assert obs['seeker_0'].shape == (20, 32, 32); print('installed hns', hns.__version__, 'from', hns.__file__)"
fi
echo "install test: ok ($prefix)"
