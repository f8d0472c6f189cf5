# shellcheck shell=bash
# tests/vcan/lib.sh: scaffolding shared by the *_inside.sh scripts, which
# source it. They run inside the vcan VM (run_in_qemu.sh) or on any Linux
# box with the CAN interface up.
#
#   vcan_init NAME             message prefix NAME; $work = a temporary
#                              directory; at exit the tracked processes are
#                              killed and $work is removed
#   vcan_track PID / vcan_untrack PID
#                              background processes to kill at exit
#   vcan_at_exit FUNC          FUNC runs at exit, before the processes are killed
#   vcan_show LABEL FILE [N]   printed by fail() (first N lines, else all)
#   fail MSG...                prints MSG, the shown files and "verdict FAIL"; exit 1
#   vcan_note MSG...           prints "NAME: MSG"
#   need_cmds CMD...           fail() unless every CMD is on PATH
#   wait_for FILE PATTERN TENTHS [PID]
#                              bounded wait (TENTHS x 0.1 s) for a line of FILE
#                              matching PATTERN (grep); returns 1 on timeout or
#                              as soon as PID has exited without the line
#   candump_start SPEC FILE    starts `candump -L SPEC >FILE` (SPEC: IFNAME or
#                              IFNAME,filters - it must let 18DA0F00 through),
#                              returns once candump has recorded a probe
#                              frame 18DA0F00#01; sets dump_pid (tracked)
#   stop_pid PID [SIGNAL]      sends SIGNAL (default TERM), waits, untracks;
#                              returns PID's exit status
#   pass                       prints "verdict PASS" and exits 0
#   vcan_python SCRIPT ARGS... runs /usr/bin/python3 SCRIPT ARGS...; with
#                              AUVPLAN_VCAN_CHECK_DIR set (the aarch64 VM,
#                              which has no Python: run_in_qemu.sh) it copies
#                              each ARG that is a file under $work there,
#                              appends the command to its checks.sh (run on
#                              the host after the VM) and returns 0
#   vcan_has_python            true unless the checks are deferred that way

_vcan_name=vcan
_vcan_pids=""
_vcan_show=()
_vcan_at_exit=()
work=""
dump_pid=""

_vcan_cleanup() {
  local p f
  for f in "${_vcan_at_exit[@]}"; do "$f"; done
  for p in $_vcan_pids; do kill "$p" 2>/dev/null; done
  [ -n "$work" ] && rm -rf "$work"
}

vcan_init() {
  _vcan_name=$1
  work=$(mktemp -d) || {
    echo "$_vcan_name: FAIL: mktemp -d"
    exit 1
  }
  trap _vcan_cleanup EXIT
}

vcan_track() { _vcan_pids="$_vcan_pids $1"; }

vcan_at_exit() { _vcan_at_exit+=("$1"); }

vcan_untrack() {
  local p keep=""
  for p in $_vcan_pids; do [ "$p" = "$1" ] || keep="$keep $p"; done
  _vcan_pids=$keep
}

vcan_show() { _vcan_show+=("$1|$2|${3:-}"); }

vcan_note() { echo "$_vcan_name: $*"; }

fail() {
  local entry label file lines
  echo "$_vcan_name: FAIL: $*"
  for entry in "${_vcan_show[@]}"; do
    IFS='|' read -r label file lines <<<"$entry"
    if [ -n "$lines" ]; then
      echo "--- $label (first $lines lines)"
      head -n "$lines" "$file" 2>/dev/null
    else
      echo "--- $label"
      cat "$file" 2>/dev/null
    fi
  done
  echo "$_vcan_name: verdict FAIL"
  exit 1
}

pass() {
  echo "$_vcan_name: verdict PASS"
  exit 0
}

need_cmds() {
  local c
  for c in "$@"; do
    command -v "$c" >/dev/null 2>&1 || fail "'$c' not found (can-utils / iproute2 / python3 not installed?)"
  done
}

wait_for() {
  local i
  for ((i = 0; i < $3; i++)); do
    grep -q -- "$2" "$1" 2>/dev/null && return 0
    if [ -n "${4:-}" ] && ! kill -0 "$4" 2>/dev/null; then
      grep -q -- "$2" "$1" 2>/dev/null
      return
    fi
    sleep 0.1
  done
  return 1
}

candump_start() {
  local ifname=${1%%,*} i
  candump -L "$1" >"$2" &
  dump_pid=$!
  vcan_track "$dump_pid"
  for ((i = 0; i < 100; i++)); do
    cansend "$ifname" 18DA0F00#01
    grep -q '18DA0F00#01' "$2" && return 0
    sleep 0.1
  done
  fail "candump did not start"
}

stop_pid() {
  local rc=0
  kill -"${2:-TERM}" "$1" 2>/dev/null
  wait "$1" || rc=$?
  vcan_untrack "$1"
  return "$rc"
}

vcan_has_python() { [ -z "${AUVPLAN_VCAN_CHECK_DIR:-}" ]; }

_vcan_deferred=0
vcan_python() {
  if vcan_has_python; then
    /usr/bin/python3 "$@"
    return
  fi
  local dir=$AUVPLAN_VCAN_CHECK_DIR a line
  _vcan_deferred=$((_vcan_deferred + 1))
  line="python3"
  for a in "$@"; do
    if [ -n "$work" ] && [ -f "$a" ] && [ "${a#"$work"/}" != "$a" ]; then
      cp "$a" "$dir/$_vcan_deferred-$(basename "$a")" || fail "cannot copy $a to $dir"
      a="$_vcan_deferred-$(basename "$a")"
    fi
    line="$line $(printf '%q' "$a")"
  done
  echo "$line || rc=1" >>"$dir/checks.sh" || fail "cannot write $dir/checks.sh"
  vcan_note "deferred to the host: $line"
}
