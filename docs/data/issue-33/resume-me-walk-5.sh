#!/usr/bin/env bash
# Resume of me-walk-5 (killed at 21,600 of 25,000 evaluations), one thread, nice 19.
d=/work/runs-friction/q2.d
echo "$(date -u +%FT%TZ) start me-walk-5-resume (load $(cut -d' ' -f1-3 /proc/loadavg))" >> $d/queue.log
start=$(date +%s)
nice -n 19 /work/inst-friction2/bin/evomotion /work/wt-friction/examples/experiments/archive.scm --resume --threads 1 --out /work/runs-friction/me-walk-5 > $d/me-walk-5-resume.log 2>&1
rc=$?
echo "$(date -u +%FT%TZ) end me-walk-5-resume rc=$rc $(( $(date +%s) - start )) s (load $(cut -d' ' -f1-3 /proc/loadavg))" >> $d/queue.log
