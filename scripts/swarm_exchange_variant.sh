#!/bin/sh
# Prints scenarios/swarm_exchange.xml as shipped (on) or as one of the
# variants docs/results/swarm.md compares it with; each differs from the
# shipped file only in what its name says:
#   off      exchange switched off (the controllers' `exchange` parameter)
#   better   exchange on, but a network is taken when its sender's fitness is
#            above the receiver's last evaluation (exchangeAccept=better)
#   every5s  as better, with a broadcast every 5 s instead of 30 s
#            (exchangeInterval 500 ticks)
#   scripts/swarm_exchange_variant.sh off > /tmp/swarm_isolated.xml
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
file="$here/scenarios/swarm_exchange.xml"
better='s|<Param name="exchangeAccept" value="best"/>|<Param name="exchangeAccept" value="better"/>|'
case "${1:-}" in
  on) cat "$file" ;;
  off) sed 's|<Param name="exchange" value="true"/>|<Param name="exchange" value="false"/>|' "$file" ;;
  better) sed "$better" "$file" ;;
  every5s) sed "$better"'; s|<Param name="exchangeInterval" value="3000"/>|<Param name="exchangeInterval" value="500"/>|' "$file" ;;
  *) echo "usage: swarm_exchange_variant.sh on|off|better|every5s" >&2; exit 2 ;;
esac
