# Sourced by the install tests: scratch_dir DIR makes DIR empty for this
# test. It removes DIR only if an earlier run of these tests made it (the
# marker file), never anything else.
# SPDX-License-Identifier: GPL-3.0-or-later
scratch_marker=.glassgrind-install-test
scratch_dir() {
  local dir=$1
  if [ -e "$dir" ]; then
    if [ ! -f "$dir/$scratch_marker" ]; then
      echo "FAIL: $dir exists and was not made by the install tests: not removing it" >&2
      exit 1
    fi
    rm -rf -- "$dir"
  fi
  mkdir -p -- "$dir"
  : > "$dir/$scratch_marker"
}
fail() { echo "FAIL: $*" >&2; exit 1; }
