#!/usr/bin/env bash
# Runs a command inside a private network namespace whose only interface is
# lo, with multicast on, so DDS discovery of a test can neither leave this
# machine nor meet another test. Falls back to plain loopback (the default
# configuration pins both vendors to 127.0.0.1) where namespaces are not
# available, and says so.
set -euo pipefail
if [[ $(id -u) -eq 0 ]] && command -v unshare >/dev/null && unshare --net true 2>/dev/null; then
  exec unshare --net sh -c 'ip link set lo up && ip link set lo multicast on && exec "$@"' netns-run "$@"
fi
echo "netns-run: no network namespace available; running on loopback" >&2
exec "$@"
