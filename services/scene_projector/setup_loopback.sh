#!/bin/sh
# Adds the loopback addresses the scene projector serves its four GigE Vision cameras on
# (deploy/config/camera_*.yaml: 127.0.0.11-14). Aravis' fake camera binds only to an address
# that an interface has; lo has only 127.0.0.1 by default. Needs root (CAP_NET_ADMIN);
# idempotent. Usage: setup_loopback.sh [first_last_octet] [count]   (default 11 4)
set -e
first=${1:-11}
count=${2:-4}
i=0
while [ "$i" -lt "$count" ]; do
  a="127.0.0.$((first + i))"
  if ! ip -4 addr show dev lo | grep -q "inet $a/"; then
    ip addr add "$a/8" dev lo
    echo "added $a to lo"
  fi
  i=$((i + 1))
done
