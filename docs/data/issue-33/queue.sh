#!/usr/bin/env bash
# Runs the commands of a queue file one after another (one per line), each at nice 19, logging
# to LOG.d/NAME.log; a line "NAME<TAB>COMMAND". Skips a NAME whose .done exists.
set -u
q=$1
d=$q.d
mkdir -p "$d"
while IFS=$'\t' read -r name cmd; do
  [ -z "$name" ] && continue
  case "$name" in \#*) continue;; esac
  [ -e "$d/$name.done" ] && continue
  echo "$(date -u +%FT%TZ) start $name (load $(cut -d' ' -f1-3 /proc/loadavg))" >> "$d/queue.log"
  start=$(date +%s)
  nice -n 19 bash -c "$cmd" > "$d/$name.log" 2>&1
  rc=$?
  echo "$(date -u +%FT%TZ) end $name rc=$rc $(( $(date +%s) - start )) s (load $(cut -d' ' -f1-3 /proc/loadavg))" >> "$d/queue.log"
  [ $rc -eq 0 ] && touch "$d/$name.done"
done < "$q"
