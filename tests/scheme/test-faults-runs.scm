;;; tests/scheme/test-faults-runs.scm: misuse and faults, round three (issue 35): replay, live
;;; runs, edits, the checkpoint lock, reports and plots. Each case once lost data, hung, crashed
;;; or misbehaved silently; docs/reliability.md ("Misuse and faults, round three") lists the
;;; promises these tests prove.
(use-modules (srfi srfi-1) (srfi srfi-64) (ice-9 textual-ports) (ice-9 format) (ice-9 regex)
             (ice-9 popen) (ice-9 threads)
             (evomotion) (harness)
             ((evomotion checkpoints) #:select (call-with-checkpoint-lock))
             ((evomotion metadata) #:select (controller-with-meta)))

(define (key-of c) (and (pair? c) (car c)))
(define (subr-of c) (and (pair? c) (pair? (cdr c)) (cadr c)))
(define (message-of c) (and (pair? c) (evomotion-error? c) (evomotion-error-message c)))
(define (error-saying? c key subr . words)
  "True if C is a condition of KEY raised by SUBR whose message contains every string in WORDS."
  (and (eq? (key-of c) key) (equal? (subr-of c) subr)
       (every (lambda (w) (string-contains (message-of c) w)) words)))
(define (usage-error-of? c subr . words) (apply error-saying? c 'evomotion-usage-error subr words))
(define (quiet thunk)
  "THUNK's value and what it printed, as (VALUE . OUTPUT)."
  (let* ((value #f) (out (with-output-to-string (lambda () (set! value (thunk))))))
    (cons value out)))
(define (genomes c) (map (lambda (d) (genome->string (controller-genome c d))) (controller-dofs c)))
(define (read-text file) (call-with-input-file file get-string-all #:encoding "UTF-8"))
(define (write-text file text)
  (call-with-output-file file (lambda (port) (display text port)) #:encoding "UTF-8"))
(define (shell-line command)
  "The first line COMMAND prints (it may go on running in the background)."
  (let* ((port (open-input-pipe command)) (line (get-line port)))
    line))
(define (with-timeout seconds thunk)
  "THUNK's value, or 'timeout if it has not returned after SECONDS (it is left running)."
  (let ((t (call-with-new-thread (lambda () (catch #t thunk (lambda args (cons 'raised args)))))))
    (join-thread t (+ (current-time) seconds) 'timeout)))

(define task (task-with walk-task #:max-steps 20))
(define (tiny . args)
  "A tiny, quiet evolve of TASK with ARGS."
  (apply evolve task #:pop 6 #:generations 2 #:seed 5 #:threads 1 #:progress #f args))

(test-begin "faults-runs")

;;; Items 1 and 2, and replay-run 5: replay-run truncated the replayed run's own checkpoint when
;;; #:checkpoint spelled its directory differently, and overwrote another run's checkpoint.
(test-group "replay-run never writes into the replayed run or another run"
  (let* ((d (temp-file "replayed"))
         (o (temp-file "other"))
         (_ (quiet (lambda () (tiny #:checkpoint d #:keep 5) (tiny #:checkpoint o #:seed 6 #:keep 5))))
         (first (string-append d "/checkpoint-000000.scm"))
         (before (read-text first))
         (other (string-append o "/checkpoint-000000.scm"))
         (other-before (read-text other)))
    (for-each (lambda (spelling)
                (let ((c (condition-of (lambda () (quiet (lambda () (replay-run d #:checkpoint spelling)))))))
                  (test-assert (format #f "#:checkpoint ~s is refused as the run itself" (basename spelling))
                    (usage-error-of? c "replay-run" "replayed directory"))))
              (list (string-append d "/") (string-append d "/.") (string-append (dirname d) "/./" (basename d))))
    (let ((link (temp-file "replayed-link")))
      (symlink d link)
      (test-assert "and through a symbolic link"
        (usage-error-of? (condition-of (lambda () (quiet (lambda () (replay-run d #:checkpoint link))))) "replay-run")))
    (test-equal "the run's checkpoint is intact" before (read-text first))
    (test-assert "#:checkpoint holding another run's checkpoints is refused"
      (usage-error-of? (condition-of (lambda () (quiet (lambda () (replay-run d #:checkpoint o))))) "replay-run"
                       "already holds the checkpoints"))
    (test-equal "the other run's checkpoint is intact" other-before (read-text other))
    (let ((lock (string-append o "/evomotion.lock")) (sleeper (shell-line "sleep 30 >/dev/null & echo $!")))
      ;; a live holder of the destination's lock (as evolve would be) refuses the replay too
      (let ((fresh (temp-file "fresh-locked")))
        (mkdir fresh)
        (write-text (string-append fresh "/evomotion.lock")
                    (format #f "~a ~a~%" sleeper
                            (list-ref (string-tokenize (let ((t (read-text (format #f "/proc/~a/stat" sleeper))))
                                                         (substring t (+ 1 (string-rindex t #\))))))
                                      19)))
        (test-assert "a destination locked by a live run is refused"
          (usage-error-of? (condition-of (lambda () (quiet (lambda () (replay-run d #:checkpoint fresh))))) "replay-run" "in use"))
        (test-equal "nothing was copied into it" '() (checkpoint-files fresh)))
      (kill (string->number sleeper) SIGTERM))
    (let ((fresh (temp-file "fresh-failing")) (file (temp-file "not-a-dir")))
      (write-text file "x")
      (test-assert "a bad #:out is refused before anything is copied"
        (usage-error-of? (condition-of (lambda () (quiet (lambda () (replay-run d #:checkpoint fresh #:out file))))) "replay-run" "#:out"))
      (test-assert "a replay failing before its first checkpoint leaves #:checkpoint empty"
        (and (evomotion-error? (condition-of (lambda () (quiet (lambda () (replay-run d #:checkpoint fresh #:task 'no-task))))))
             (null? (checkpoint-files fresh))))
      (test-assert "so it can be tried again" (result? (car (quiet (lambda () (replay-run d #:checkpoint fresh)))))))
    (let ((fresh (temp-file "fresh")))
      (test-assert "a fresh directory is replayed into"
        (result? (car (quiet (lambda () (replay-run d #:checkpoint fresh))))))
      (test-assert "and holds the replay's checkpoints" (pair? (checkpoint-files fresh)))))
  (test-assert "(replay-run 5) names replay-run"
    (let ((c (condition-of (lambda () (replay-run 5))))) (and (evomotion-usage-error? c) (equal? (subr-of c) "replay-run")))))

;;; Also: replay-individual read the generation from the name with (substring 11 17).
(test-group "replay-individual reads checkpoint names past generation 999999"
  (let* ((d (temp-file "gen-names"))
         (_ (quiet (lambda () (tiny #:checkpoint d #:keep 5))))
         (big (temp-file "gen-1000000")))
    (mkdir big)
    (copy-file (string-append d "/checkpoint-000001.scm") (string-append big "/checkpoint-1000000.scm"))
    (let ((c (catch #t (lambda () (replay-individual big 1000000 2)) (lambda args args))))
      (test-assert "replay-individual of generation 1000000 returns a controller" (controller? c))
      (test-equal "the individual is read from that generation's checkpoint"
        (genomes (vector-ref (result-population (car (quiet (lambda () (resume d))))) 2))
        (and (controller? c) (genomes c)))
      (test-equal "with its generation" 1000000 (and (controller? c) (assq-ref (controller-meta c) 'generation))))))

;;; Item 7: a live run whose hook paused or stopped its own run deadlocked.
(test-group "a live run's hook may pause or stop its own run"
  (define (start-with hook)
    (let* ((box #f)
           (r (start-evolve task #:pop 6 #:generations 4 #:seed 5 #:threads 1
                            #:on-generation (lambda (e) (let wait () (unless box (usleep 1000) (wait)))
                                                    (hook box e) #f))))
      (set! box r)
      r))
  (let* ((waited #f)
         (r (start-with (lambda (r e)
                          (when (= (assq-ref e 'generation) 1)
                            (set! waited (condition-of (lambda () (run-wait r))))
                            (run-stop! r))))))
    (let ((result (with-timeout 60 (lambda () (run-wait r)))))
      (test-assert "run-stop! in the hook stops the run (no deadlock)" (result? result))
      (test-equal "after that generation" 1 (and (result? result) (result-generation result))))
    (test-assert "run-wait in the hook is refused, naming run-wait" (usage-error-of? waited "run-wait" "own thread")))
  (let* ((answer #f)
         (r (start-with (lambda (r e) (when (= (assq-ref e 'generation) 1) (set! answer (run-pause! r)))))))
    (test-assert "run-pause! in the hook pauses the run at that boundary"
      (eq? 'paused (with-timeout 60 (lambda () (let loop () (if (eq? (run-state r) 'paused) 'paused (begin (usleep 2000) (loop))))))))
    (test-equal "it returned #t at once" #t answer)
    (test-equal "after generation 1" 1 (run-generation r))
    (run-continue! r)
    (let ((result (with-timeout 60 (lambda () (run-wait r)))))
      (test-assert "and continues to the end" (and (result? result) (result-complete? result))))))

;;; Item 3: (run-edit! R #:tournament 2000000) was recorded and killed the run in breed, and
;;; every resume the same way; evolve took #:tournament 2000000 too and died after generation 0.
(test-group "run edits are checked as evolve checks its options"
  (let ((dir (temp-file "bad-tournament")))
    (test-assert "evolve #:tournament 2000000 is refused before any work"
      (usage-error-of? (condition-of (lambda () (tiny #:tournament 2000000 #:checkpoint dir))) "evolve" "tournament"))
    (test-assert "nothing was written" (not (file-exists? dir))))
  (test-assert "evolve #:edits with such a tournament is refused, naming the generation"
    (usage-error-of? (condition-of (lambda () (tiny #:edits '((1 tournament 2000000))))) "evolve" "generation 1" "tournament"))
  (test-assert "evolve #:edits injecting more controllers than the population is refused"
    (let ((text (controller->string (vector-ref (result-population (tiny)) 0) #:meta '())))
      (usage-error-of? (condition-of (lambda () (tiny #:edits (map (lambda (k) (list 1 'inject text)) (iota 7)))))
                       "evolve" "7 controllers injected" "population of 6")))
  (let* ((dir (temp-file "live-edits"))
         (r (start-evolve task #:pop 6 #:generations 6 #:seed 5 #:threads 1 #:checkpoint dir #:keep 10)))
    (run-pause! r)
    (test-assert "run-edit! #:tournament 2000000 is refused, naming run-edit!"
      (usage-error-of? (condition-of (lambda () (run-edit! r #:tournament 2000000))) "run-edit!" "tournament"))
    (test-equal "and not queued" '() (assq-ref (run-status r) 'pending))
    (test-assert "injecting 7 controllers into a population of 6 is refused, naming run-inject!"
      (usage-error-of? (condition-of (lambda () (apply run-inject! r (make-list 7 (run-best r)))))
                       "run-inject!" "population of 6"))
    (test-equal "a valid edit is still taken" '((tournament 3)) (run-edit! r #:tournament 3))
    (run-continue! r)
    (let ((result (run-stop! r)))
      (test-assert "the run ends" (result? result))
      (test-assert "and resumes from its checkpoints"
        (result? (car (quiet (lambda () (resume dir #:generations 7)))))))))

;;; Item 4: two runs taking a stale lock together could both have it (check-then-act); a zombie
;;; process counted as a holder.
(test-group "the checkpoint lock is atomic and ignores zombies"
  (let* ((dir (temp-file "zombie-lock"))
         ;; sh runs `sleep 0` in the background and execs a sleep that never reaps it: a zombie
         (zombie (string->number (shell-line "sh -c 'sleep 0 & echo $!; exec sleep 5' 2>/dev/null")))
         (stat-text (lambda () (false-if-exception (read-text (format #f "/proc/~a/stat" zombie))))))
    (let wait ((n 0)) (when (and (< n 200) (not (string-contains (or (stat-text) "") ") Z "))) (usleep 10000) (wait (+ n 1))))
    (test-assert "the holder named in the lock is a zombie" (string-contains (or (stat-text) "") ") Z "))
    (mkdir dir)
    (let ((t (stat-text)))
      (write-text (string-append dir "/evomotion.lock")
                  (format #f "~a ~a~%" zombie (list-ref (string-tokenize (substring t (+ 1 (string-rindex t #\))))) 19))))
    (test-assert "a run takes over the zombie's lock" (result? (tiny #:checkpoint dir)))
    (test-assert "and releases it" (not (file-exists? (string-append dir "/evomotion.lock")))))
  (let* ((dir (temp-file "race-lock"))
         (go (string-append dir "/go"))
         (rounds 8)
         (load-path (string-join %load-path ":"))
         (compiled (string-join %load-compiled-path ":"))
         (script (temp-file "race.scm")))
    (mkdir dir)
    (write-text script
                (format #f "(use-modules ((evomotion checkpoints) #:select (call-with-checkpoint-lock)))
(define dir ~s) (define me (cadr (command-line)))
(call-with-output-file (string-append dir \"/ready-\" me) (lambda (p) #t))
(let wait () (unless (file-exists? ~s) (usleep 200) (wait)))
(display (catch #t (lambda () (call-with-checkpoint-lock dir \"race\" (lambda () (usleep 300000) \"got\")))
                (lambda args \"refused\")))
" dir go))
    (let ((both
           (count
            (lambda (round)
              (for-each (lambda (f) (false-if-exception (delete-file (string-append dir "/" f)))) '("go" "ready-a" "ready-b"))
              ;; a stale lock, the normal state after a kill
              (write-text (string-append dir "/evomotion.lock") "999999999 1\n")
              (let* ((run (lambda (me) (open-input-pipe (format #f "GUILE_LOAD_PATH=~a GUILE_LOAD_COMPILED_PATH=~a guile -s ~a ~a 2>&1"
                                                                load-path compiled script me))))
                     (a (run "a")) (b (run "b")))
                (let wait ((n 0))
                  (unless (or (> n 3000) (and (file-exists? (string-append dir "/ready-a")) (file-exists? (string-append dir "/ready-b"))))
                    (usleep 10000) (wait (+ n 1))))
                (write-text go "")
                (let ((outs (map (lambda (p) (let ((s (get-string-all p))) (close-pipe p) s)) (list a b))))
                  (unless (= 1 (count (lambda (s) (string-contains s "got")) outs))
                    (format #t "round ~a: ~s~%" round outs))
                  (= 2 (count (lambda (s) (string-contains s "got")) outs)))))
            (iota rounds))))
      (test-equal (format #f "two runs started together on a stale lock: never both hold it (~a rounds)" rounds) 0 both))))

;;; Item 8: read-stats (--report, --plot) blocked on a FIFO and read /dev/zero without limit.
(test-group "read-stats reads only regular files, as the other readers"
  (let ((fifo (temp-file "stats.tsv")))
    (mknod fifo 'fifo #o600 0)
    (let ((c (with-timeout 10 (lambda () (read-stats fifo)))))
      (test-assert "a FIFO is refused at once, naming read-stats and the file"
        (and (pair? c) (eq? (car c) 'raised) (error-saying? (cdr c) 'evomotion-error "read-stats" fifo "a FIFO")))))
  (let ((c (with-timeout 10 (lambda () (read-stats "/dev/zero")))))
    (test-assert "/dev/zero is refused at once" (and (pair? c) (eq? (car c) 'raised)
                                                     (error-saying? (cdr c) 'evomotion-error "read-stats" "character device"))))
  (test-assert "(read-stats 5) names read-stats"
    (let ((c (condition-of (lambda () (read-stats 5))))) (and (evomotion-usage-error? c) (equal? (subr-of c) "read-stats")))))

;;; Item 9: --report of a run with max-steps 2e6 embedded 600 MB of motion.
(test-group "a run report bounds the motion it embeds"
  (let* ((long (task-with walk-task #:max-steps 2000000))
         (still (make-controller (map (lambda (d) (cons d (string->genome "0" (task-operators long)))) (task-dofs long))
                                 #:creature 'sims))
         (file (temp-file "long.html"))
         (step (assq-ref (task-settings long) 'step)))
    (write-run-report file #:task long #:best still)
    (let ((html (read-text file)))
      (test-assert "the report says the motion is sampled, and at what rate"
        (string-contains html (format #f "sampled at ~a frames per second, not 30"
                                      (let ((s (format #f "~,4f" (/ 9000 (* 2000000 step)))))
                                        (string-trim-right (string-trim-right s #\0) #\.)))))
      (test-assert "and that it embeds at most 9000 frames" (string-contains html "at most 9000 frames")))
    (let ((short (temp-file "short.html")))
      (write-run-report short #:task task #:best still)
      (test-assert "a run of ordinary length is not sampled" (not (string-contains (read-text short) "motion-sampled"))))))

;;; Item 11: a non-finite phase in the last generation made evolve fail at its end, with nothing
;;; written.
(test-group "a non-finite phase is refused when it is produced"
  (let* ((dir (temp-file "phase"))
         (bad (task-with task #:phase (lambda (g n) (if (= g 1) +inf.0 0.5))))
         (c (condition-of (lambda () (evolve bad #:pop 6 #:generations 3 #:seed 5 #:threads 1 #:progress #f #:checkpoint dir)))))
    (test-assert "evolve names the phase procedure, the value and the generation"
      (error-saying? c 'evomotion-error "evolve" "phase procedure" "+inf.0" "generation 1 of 3"))
    (test-equal "the checkpoint before it is kept" 1 (length (checkpoint-files dir))))
  (test-assert "(gritz-phase -1 10) is refused, not a complex number"
    (usage-error-of? (condition-of (lambda () (gritz-phase -1 10))) "gritz-phase" "-1"))
  (test-equal "(gritz-phase 0 10)" 0.0 (gritz-phase 0 10)))

;;; Item 13: an unwritable #:out was found after the last generation, losing the run.
(test-group "#:out is checked before any work"
  (let* ((file (temp-file "a-file"))
         (calls 0)
         (counting (task-with task #:fitness (lambda (run phase) (set! calls (+ calls 1)) 0.0))))
    (write-text file "x")
    (for-each (lambda (out)
                (let ((c (condition-of (lambda () (evolve counting #:pop 6 #:generations 2 #:threads 1 #:progress #f #:out out)))))
                  (test-assert (format #f "evolve #:out ~s is refused, naming #:out" out) (usage-error-of? c "evolve" "#:out"))))
              (list file (string-append file "/sub") "/proc/evomotion-no-such-dir"))
    (test-equal "no individual was scored" 0 calls)
    (let ((dir (temp-file "out-resume")))
      (quiet (lambda () (tiny #:checkpoint dir)))
      (test-assert "resume #:out is checked too"
        (usage-error-of? (condition-of (lambda () (resume dir #:out (string-append file "/sub") #:progress #f))) "resume" "#:out")))
    (let* ((scored 0)
           (dx (make-descriptor 'x (lambda (run) (set! scored (+ scored 1)) (vector-ref (run-final-position run) 0))
                                #:range '(0 . 1)))
           (dir (temp-file "out-archive")))
      (test-assert "so is evolve-archive's"
        (usage-error-of? (condition-of (lambda () (evolve-archive task #:descriptors (list dx) #:cells 4 #:evaluations 20 #:batch 10
                                                                  #:threads 1 #:progress #f #:out file)))
                         "evolve-archive" "#:out"))
      (test-equal "before any evaluation" 0 scored)
      (quiet (lambda () (evolve-archive task #:descriptors (list dx) #:cells 4 #:evaluations 20 #:batch 10 #:threads 1
                                        #:progress #f #:checkpoint dir)))
      (test-assert "and resume-archive's"
        (usage-error-of? (condition-of (lambda () (resume-archive dir #:descriptors (list dx) #:evaluations 40 #:progress #f
                                                                  #:out (string-append file "/sub"))))
                         "resume-archive" "#:out")))))

;;; Item 14: +-1e308 gave nan coordinates in plot-series, the report's curves and plot-lineage.
(define nan-coordinate (make-regexp "[\"', ][-+]?nan"))
(test-group "plots never draw nan coordinates"
  (let ((file (temp-file "huge.svg")))
    (plot-series file '(0 1 2 3) '(("huge" . (1e308 -1e308 1.0 2.0))))
    (let ((svg (read-text file)))
      (test-assert "plot-series: no nan" (not (regexp-exec nan-coordinate svg)))
      (test-assert "the values beyond the limit are stated" (string-contains svg "2 values beyond"))
      (test-assert "the others are drawn" (string-contains svg "<polyline"))))
  (test-assert "plot-series refuses x values it cannot place"
    (usage-error-of? (condition-of (lambda () (plot-series (temp-file "x.svg") '(0 1e308) '(("a" . (1 2)))))) "plot-series"))
  (let* ((r (tiny))
         (history (map (lambda (e v) (cons (cons 'best v) (alist-delete 'best e)))
                       (result-history r) '(1e308 -1e308)))
         (file (temp-file "huge.html")))
    (write-run-report file #:task task #:best (result-best r) #:history history)
    (let ((html (read-text file)))
      (test-assert "the report's curves: no nan" (not (regexp-exec nan-coordinate html)))
      (test-assert "and the values left out are stated" (string-contains html "values beyond"))))
  (let* ((c (vector-ref (result-population (tiny)) 0))
         (with (controller-with-meta "test" c '((generation . 2) (index . 0)
                                                (lineage . ((2 0 crossover 0 1 0 0 0 0 1e308)
                                                            (1 0 reproduction 0 -1 0 0 0 0 -1e308)
                                                            (0 0 random -1 -1 0 0 0 0 1.5))))))
         (file (temp-file "lineage.svg")))
    (plot-lineage with file)
    (let ((svg (read-text file)))
      (test-assert "plot-lineage: no nan" (not (regexp-exec nan-coordinate svg)))
      (test-assert "plot-lineage states the ancestors off the scale" (string-contains svg "2 ancestors with a fitness beyond")))
    (let ((bad (controller-with-meta "test" c '((lineage . ((0 x random -1 -1 0 0 0 0 1.5)))))))
      (test-assert "a bad lineage record is named by plot-lineage's lineage, not <"
        (usage-error-of? (condition-of (lambda () (plot-lineage bad (temp-file "bad.svg")))) "lineage" "bad lineage record" "index")))))

;;; Item 15, the small ones.
(test-group "small misuses say what is wrong"
  (test-assert "string->input \"(((\" names string->input"
    (usage-error-of? (condition-of (lambda () (string->input "((("))) "string->input" "(((" ))
  (test-assert "string->input \"time x\" is not silently time"
    (usage-error-of? (condition-of (lambda () (string->input "time x"))) "string->input" "time x"))
  (test-equal "string->input \"(pos y root)\"" '(pos y root) (string->input "(pos y root)"))
  (let* ((dir (temp-file "ctrl-c-gen0"))
         ;; many episodes of some length: the interrupt lands while generation 0 is evaluated
         (stopping (task-with walk-task #:max-steps 400 #:fitness (lambda (run phase) (interrupt-evolution) 0.0)))
         (out (cdr (quiet (lambda () (evolve stopping #:pop 60 #:generations 2 #:threads 1 #:progress #f #:checkpoint dir))))))
    (test-assert (string-append "Ctrl-C before generation 0 ends says no checkpoint was written: " out)
      (and (string-contains out "no checkpoint was written") (not (string-contains out "checkpoints kept")))))
  (let* ((out (temp-file "report-out"))
         (_ (quiet (lambda () (tiny #:out out #:checkpoint (string-append out "/checkpoints") #:keep 3))))
         (run.scm (string-append out "/run.scm"))
         (text (read-text run.scm)))
    (for-each (lambda (bad)
                (write-text run.scm (regexp-substitute #f (string-match "\\(seconds [^)]*\\)" text) 'pre (format #f "(seconds ~a)" bad) 'post))
                (test-assert (format #f "report-run with (seconds ~a) in run.scm names report-run, the file and seconds" bad)
                  (error-saying? (condition-of (lambda () (report-run out))) 'evomotion-parse-error "report-run" run.scm "seconds")))
              '("\"x\"" "+inf.0" "+nan.0"))
    ;; The error is at the (seconds ...) form: line 3 of what write-run-info writes (a comment,
    ;; then (evomotion-run 1)), column 1; with two blank lines and a comment before it, line 6.
    (let ((line-of (lambda (t)
                     (write-text run.scm t)
                     (let ((c (condition-of (lambda () (report-run out)))))
                       (and c (eq? (car c) 'evomotion-parse-error) (list-ref (list-ref c 4) 1))))))
      (test-equal "the error names the line of the (seconds ...) form" 3
                  (line-of (regexp-substitute #f (string-match "\\(seconds [^)]*\\)" text) 'pre "(seconds -1)" 'post)))
      (test-equal "past blank lines and comments" 6
                  (line-of (regexp-substitute #f (string-match "\\(seconds [^)]*\\)" text) 'pre "\n\n;; edited\n(seconds -1)" 'post))))
    (delete-file run.scm)
    (let* ((files (checkpoint-files (string-append out "/checkpoints"))))
      (truncate-file (car files) 100)
      (let ((printed (cdr (quiet (lambda () (report-run out))))))
        (test-assert "a truncated newest checkpoint is passed over, saying so" (string-contains printed "cannot use"))
        (test-assert "for the one before it: the report has the run's settings"
          (string-contains (read-text (string-append out "/report.html")) "evolve settings"))))))

(test-exit "faults-runs")
