# Sourced by the tests whose checks run in Node.js on packages pinned by a package-lock.json
# (tests/ros2_wire, tests/viz_live, tests/mcap_readers).
#   require_node WHO              exits unless node and npm are there, Node.js >= 20
#   install_pinned WHO FROM DIR   copies FROM's package.json, package-lock.json and *.mjs into
#                                 DIR and installs the pinned packages there: `npm ci --offline`
#                                 from npm's cache when it has them, else `npm ci` from the
#                                 registry; nothing is reinstalled while the lock file is unchanged
#                                 (DIR is in the build folder, never the source tree)
require_node() {
  local who=$1 tool
  for tool in node npm; do
    command -v "$tool" >/dev/null || { echo "$who: FAIL: $tool not found (Node.js >= 20 needed)" >&2; exit 1; }
  done
  if (($(node -p 'process.versions.node.split(".")[0]') < 20)); then
    echo "$who: FAIL: Node.js $(node --version) found, >= 20 needed" >&2
    exit 1
  fi
}

install_pinned() {
  local who=$1 from=$2 dir=$3
  mkdir -p "$dir"
  cp "$from/package.json" "$from/package-lock.json" "$from"/*.mjs "$dir/"
  local stamp=$dir/node_modules/.fuzzynav-package-lock.json
  if ! cmp -s "$dir/package-lock.json" "$stamp" 2>/dev/null; then
    if ! (cd "$dir" && npm ci --offline --no-audit --no-fund >npm-ci.log 2>&1); then
      echo "$who: npm's cache lacks a package, installing from the registry"
      (cd "$dir" && npm ci --no-audit --no-fund)
    fi
    cp "$dir/package-lock.json" "$stamp"
  fi
  echo "$who: $(node --version), $(cd "$dir" && npm ls --depth=0 2>/dev/null | tail -n +2 | tr -s ' \n' ' ')"
}
