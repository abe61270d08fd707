#!/usr/bin/env bash
# expect_exit.sh CODE REGEX COMMAND...: passes when COMMAND exits with status CODE and its
# stderr and stdout together match the extended regular expression REGEX (grep -E). Prints what
# it got otherwise. A signal or a timeout is a failure like any other status.
set -u
if [[ $# -lt 3 ]]; then
  echo "usage: expect_exit.sh CODE REGEX COMMAND..." >&2
  exit 2
fi
want=$1 regex=$2
shift 2
out=$(timeout 60 "$@" 2>&1)
rc=$?
if [[ ${rc} -ne ${want} ]]; then
  printf 'exit status %s, expected %s; output:\n%s\n' "${rc}" "${want}" "${out}" >&2
  exit 1
fi
if ! grep -Eq -- "${regex}" <<< "${out}"; then
  printf 'exit status %s as expected, but the output does not match /%s/:\n%s\n' "${rc}" "${regex}" "${out}" >&2
  exit 1
fi
# No leaked CLI11 bound, no uncaught exception, no bash arithmetic error of a launch script (08 read as octal).
if grep -Eq -- '1\.797|terminate called|what\(\):|value too great for base|syntax error in expression' <<< "${out}"; then
  printf 'output holds a raw bound, an uncaught exception or a bash arithmetic error:\n%s\n' "${out}" >&2
  exit 1
fi
exit 0
