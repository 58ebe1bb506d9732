#!/usr/bin/env bash
# CTest install.completion: sources the generated bash completion and checks
# what it offers (compgen through its _glassgrind function) for subcommands,
# options and option values, against the binary's own --help.
# Usage: test_completion.sh COMPLETION_FILE GLASSGRIND
# SPDX-License-Identifier: GPL-3.0-or-later
set -uo pipefail
completion=$1 glassgrind=$2
. "$(dirname "$0")/scratch.sh"
# shellcheck disable=SC1090
. "$completion" || fail "sourcing $completion"
complete -p glassgrind | grep -q -- "-F _glassgrind" || fail "no completion registered for glassgrind"

# the words offered for the command line "$@", the last word being completed
offered() {
  COMP_WORDS=("$@")
  COMP_CWORD=$(($# - 1))
  COMPREPLY=()
  _glassgrind
  printf '%s\n' "${COMPREPLY[@]}" | sort | tr '\n' ' ' | sed 's/ $//'
}
expect() {
  local want=$1
  shift
  local got
  got=$(offered "$@")
  [ "$got" = "$want" ] || fail "'$*': offered '$got', expected '$want'"
}

subcommands=$("$glassgrind" --help | awk '/^Subcommands:/{on=1; next} on && /^$/{exit} on {print $1}' | sort | tr '\n' ' ' | sed 's/ $//')
[ -n "$subcommands" ] || fail "no subcommands in --help"
expect "$subcommands" glassgrind ""
expect "simulate" glassgrind si
expect "check corner" glassgrind c
expect "--help --version" glassgrind --
expect "--engine" glassgrind simulate --en
expect "fast reference" glassgrind simulate --engine ""
expect "reference" glassgrind simulate part.ngc --engine r
expect "--decimals" glassgrind plan part.ngc --dec
# an option of a group ("Plan parameters"), not of "Options:"
expect "--period-s" glassgrind simulate --period
expect "--junit" glassgrind check scenarios/ --ju
expect "--jobs --json --junit" glassgrind check -j scenarios/ --j
# an option of another subcommand is not offered
expect "" glassgrind simulate --ju
# file names are left to bash (complete -o default)
expect "" glassgrind simulate pa
# every option of `simulate --help` is offered after `simulate --`
for opt in $("$glassgrind" simulate --help | awk '/^ +-/ {print $1}' | tr ',' '\n' | grep -- '^--' | sort -u); do
  grep -qw -- "$opt" <<< " $(offered glassgrind simulate --) " || fail "simulate $opt is not offered"
done
echo "install.completion: ok"
