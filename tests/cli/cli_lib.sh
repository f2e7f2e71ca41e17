# Shared by the CLI test scripts: a scratch folder of their own, removed on
# exit, and the two checks every case uses. Source it after setting $case.
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"

fail() { echo "FAIL: $*" >&2; exit 1; }
expect_exit() {  # expect_exit CODE CMD...: runs CMD, checks its exit code, keeps stdout/stderr in out/err
  local want=$1; shift
  set +e; "$@" >out 2>err; local got=$?; set -e
  [ "$got" -eq "$want" ] || fail "exit $got, expected $want: $* ($(head -c 600 err))"
}
