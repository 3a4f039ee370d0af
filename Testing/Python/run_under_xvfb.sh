#!/usr/bin/env bash
# Runs a command under xvfb-run (Debian's ParaView renders only through X).
# Under load, a freshly started Xvfb now and then refuses the first client
# ("bad X server connection", the client aborts before the test has done
# anything); only in that case the command is started again, on a new
# server, up to three times. Any other failure is the test's and is returned.
#   run_under_xvfb.sh DISPLAY_BASE COMMAND [ARGS...]
base="$1"; shift
log="$(mktemp)"
trap 'rm -f "$log"' EXIT
for attempt in 1 2 3; do
  xvfb-run -a -n "$base" -s "-screen 0 1280x1024x24" "$@" > >(tee "$log") 2>&1
  rc=$?
  wait
  if [ "$rc" -eq 0 ] || ! grep -q "bad X server connection" "$log"; then
    exit "$rc"
  fi
  echo "run_under_xvfb: the X server refused the connection (attempt $attempt); starting again" >&2
  base=$((base + 1))
  sleep 1
done
exit "$rc"
