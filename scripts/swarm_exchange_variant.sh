#!/bin/sh
# Prints scenarios/swarm_exchange.xml with exchange on (as shipped) or off:
# the two differ only in the value of the controllers' `exchange` parameter.
#   scripts/swarm_exchange_variant.sh off > /tmp/swarm_isolated.xml
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
case "${1:-}" in
  on) cat "$here/scenarios/swarm_exchange.xml" ;;
  off) sed 's|<Param name="exchange" value="true"/>|<Param name="exchange" value="false"/>|' \
         "$here/scenarios/swarm_exchange.xml" ;;
  *) echo "usage: swarm_exchange_variant.sh on|off" >&2; exit 2 ;;
esac
