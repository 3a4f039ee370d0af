#!/usr/bin/env bash
# Runs a command against an Xvfb of its own (Debian's ParaView renders only
# through X).
#   run_under_xvfb.sh COMMAND [ARGS...]
#
# Not xvfb-run: on a CI machine, xvfb-run's server now and then was not
# there when the client came ("bad X server connection", three servers in a
# row, no log to say why). Here:
# - Xvfb picks its display itself (-displayfd) and reports it only once it
#   listens, so no two tests race for a display number, and a display whose
#   sockets are taken by someone else is passed over;
# - the cookie is a wildcard one, valid whatever the display and host name;
# - before the command runs, a small X client checks that the server takes a
#   connection; a server that does not is logged (its own output, and what
#   connecting to its sockets gave) and replaced, up to four times;
# - the command runs once, but when it still cannot connect (it aborts with
#   "bad X server connection" before the test has done anything) it runs
#   again on a new server, up to three times, the server's log printed each
#   time. Any other failure is the test's and is returned as it is.
work="$(mktemp -d -t itao-xvfb.XXXXXX)"
xvfb_pid=
stop_server() {
  if [ -n "$xvfb_pid" ]; then
    kill "$xvfb_pid" 2>/dev/null
    wait "$xvfb_pid" 2>/dev/null
    xvfb_pid=
  fi
}
trap 'stop_server; rm -rf "$work"' EXIT

touch "$work/Xauthority"
cookie="$(od -An -N16 -tx1 /dev/urandom | tr -d ' \n')"
# family 0xffff (any), empty address and display number, MIT-MAGIC-COOKIE-1
echo "ffff 0000  0000  0012 4d49542d4d414749432d434f4f4b49452d31 0010 $cookie" |
  xauth -q -f "$work/Xauthority" nmerge - || { echo "run_under_xvfb: xauth failed" >&2; exit 1; }
export XAUTHORITY="$work/Xauthority"

# Prints what the server log and a connection to each of its sockets say.
report() {
  echo "run_under_xvfb: $1; Xvfb (display :${display:-?}, pid ${xvfb_pid:-none}) said:" >&2
  sed 's/^/  Xvfb| /' "$work/server.log" >&2
  python3 - "${display:-0}" >&2 <<'EOF'
import socket, sys
n = sys.argv[1]
for name, address in (("abstract", "\0/tmp/.X11-unix/X" + n), ("file", "/tmp/.X11-unix/X" + n)):
    s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    s.settimeout(5)
    try:
        s.connect(address)
        print("  socket %s: connects" % name)
    except OSError as e:
        print("  socket %s: %s" % (name, e))
    finally:
        s.close()
EOF
}

# Starts a server; sets display and xvfb_pid. Returns 1 when none started.
start_server() {
  display=
  rm -f "$work/display"
  mkfifo "$work/display"
  Xvfb -displayfd 3 -screen 0 1280x1024x24 -nolisten tcp -auth "$XAUTHORITY" \
    3>"$work/display" >"$work/server.log" 2>&1 &
  xvfb_pid=$!
  # The server writes its display number once it accepts connections, and
  # closes the pipe when it exits, so this read ends either way.
  read -r -t 60 display <"$work/display"
  if [ -z "$display" ]; then
    report "Xvfb did not start"
    stop_server
    return 1
  fi
  export DISPLAY=":$display"
}

# Whether an X client can open the display (Xlib through ctypes: python3 and
# libX11 come with ParaView).
probe() {
  python3 - <<'EOF'
import ctypes, sys
x = ctypes.CDLL("libX11.so.6")
x.XOpenDisplay.restype = ctypes.c_void_p
x.XCloseDisplay.argtypes = [ctypes.c_void_p]
d = x.XOpenDisplay(None)
if not d:
    sys.exit(1)
x.XCloseDisplay(d)
EOF
}

# A server that takes connections, or exit 1.
ready_server() {
  for attempt in 1 2 3 4; do
    if start_server; then
      for try in 1 2 3; do
        probe && return 0
        sleep 1
      done
      report "no X client could connect (server $attempt)"
      stop_server
    fi
    sleep "$attempt"
  done
  echo "run_under_xvfb: no X server could be started" >&2
  exit 1
}

log="$work/command.log"
for attempt in 1 2 3; do
  ready_server
  "$@" 2>&1 | tee "$log"
  rc=${PIPESTATUS[0]}
  if [ "$rc" -eq 0 ] || ! grep -q "bad X server connection" "$log"; then
    exit "$rc"
  fi
  report "the command could not connect (attempt $attempt)"
  stop_server
  sleep "$attempt"
done
exit "$rc"
