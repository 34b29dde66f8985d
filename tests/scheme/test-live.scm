;;; Live runs: start-evolve returns at once, the run is paused, edited twice (breeding rates
;;; and tournament; fitness, phase and an injected controller), continued and awaited; its
;;; edits are recorded with their generations in the result, the history, stats.tsv and the
;;; checkpoints, and a replay from generation 0 (evolve #:edits), a replay from the
;;; checkpoints (replay-run) and a resume from a middle checkpoint all end bit-identical.
(use-modules (srfi srfi-64) (srfi srfi-1) (ice-9 textual-ports) (evomotion) (harness))

(test-begin "live")

(define task (task-with walk-task #:max-steps 150))
(define walker (read-controller (string-append (dirname (dirname (or (getenv "EVO_TEST_DATA") "tests/data")))
                                               "/examples/gallery/walker.gp")))
(register-fitness! 'live-forward (lambda (run phase) (vector-ref (run-final-position run) 2)))

(define settings '(#:pop 12 #:generations 8 #:seed 5 #:threads 2))
(define (texts pop) (map controller->string (vector->list pop)))
(define (same-end? a b)
  (and (equal? (result-history a) (result-history b))
       (equal? (texts (result-population a)) (texts (result-population b)))
       (equal? (controller->string (result-best a)) (controller->string (result-best b)))
       (equal? (result-fitness a) (result-fitness b))))

(define dir (temp-file "live-checkpoints"))
(define r (apply start-evolve task #:checkpoint dir #:keep 20 settings))
(test-assert "start-evolve returns a live run" (live-run? r))
(test-assert "it is running" (memq (run-state r) '(running paused finished)))

(define g1 (run-pause! r))
(test-assert "paused at a generation boundary" (and (integer? g1) (< g1 6)))
(test-eq 'paused (run-state r))
(test-equal "the population of that generation can be taken" 12 (vector-length (run-population r)))
(test-equal "an individual carries its generation and index" (list g1 3)
  (let ((c (run-individual r 3))) (map (lambda (k) (assq-ref (controller-meta c) k)) '(generation index))))
(test-equal '((mutation 0.3) (tournament 3)) (run-edit! r #:mutation 0.3 #:tournament 3))
(test-equal "queued edits show in the status" '((mutation 0.3) (tournament 3)) (assq-ref (run-status r) 'pending))
(run-continue! r)

(define g2 (run-pause! r))
(test-assert "paused again, later" (and (integer? g2) (> g2 g1) (< g2 7)))
(run-edit! r #:fitness 'live-forward #:phase 0.5)
(test-equal 1 (run-inject! r walker))
(run-continue! r)
(define live-result (run-wait r))

(test-assert "run-wait gives evolve's result" (result? live-result))
(test-assert (result-complete? live-result))
(test-eq 'finished (run-state r))
(define edits (run-edits r))
(test-equal "the edits, with the generations they took effect at"
  `((,(+ g1 1) mutation 0.3) (,(+ g1 1) tournament 3) (,(+ g2 1) fitness live-forward) (,(+ g2 1) phase 0.5)
    (,(+ g2 1) inject ,(controller->string walker #:meta '())))
  edits)
(test-equal "the result's settings record them" edits (assq-ref (result-settings live-result) 'edits))

(define (entry-at g) (find (lambda (e) (= (assq-ref e 'generation) g)) (result-history live-result)))
(test-equal "the history marks the first edit" '((mutation 0.3) (tournament 3)) (assq-ref (entry-at (+ g1 1)) 'edits))
(test-equal "and the second, the injected controller by slot and hash"
  `((fitness live-forward) (phase 0.5) (inject 11 ,(controller-hash walker)))
  (assq-ref (entry-at (+ g2 1)) 'edits))
(test-equal "the phase edit holds from its generation on" 0.5 (assq-ref (entry-at 7) 'phase))
(test-assert "generations before it keep the task's phase" (not (= 0.5 (assq-ref (entry-at g2) 'phase))))
(test-equal "the new fitness and phase score from their generation on: the best's fitness is its Z plus half its style points"
  (call-with-values (lambda () (score (lambda (run phase) (vector-ref (run-final-position run) 2))
                                      (task-style-points task) (result-best-run live-result) 0.5))
    (lambda (f terms) f))
  (result-best-fitness live-result))

(let* ((out (temp-file "live-out")))
  (write-result live-result out)
  (let* ((lines (string-split (call-with-input-file (string-append out "/stats.tsv") get-string-all) #\newline))
         (header (string-split (car lines) #\tab)))
    (test-equal "stats.tsv has an edits column" "edits" (last header))
    (test-assert "with the edits at their generation"
      (string-contains (list-ref lines (+ g1 2)) "(mutation 0.3)"))))

(test-assert "the checkpoint records the edits" (equal? edits (checkpoint-edits dir)))

(define unedited (apply evolve task #:progress #f settings))
(test-assert "the edits changed the run" (not (same-end? live-result unedited)))

(define replayed (apply evolve task #:progress #f #:edits edits settings))
(test-assert "evolve #:edits from generation 0 ends bit-identical" (same-end? live-result replayed))

(define replayed-from-checkpoints (replay-run dir))
(test-assert "replay-run from the checkpoints ends bit-identical" (same-end? live-result replayed-from-checkpoints))

(let ((middle (temp-file "live-middle")))
  ;; The checkpoint of g2 already records the second edits: a run killed right after writing
  ;; it resumes to the same end.
  (mkdir middle)
  (copy-file (format #f "~a/checkpoint-~6,'0d.scm" dir g2) (format #f "~a/checkpoint-~6,'0d.scm" middle g2))
  (test-assert "resume from the checkpoint of the second pause ends bit-identical"
    (same-end? live-result (resume middle #:progress #f #:threads 2))))

(let ((middle (temp-file "live-middle-2")))
  (mkdir middle)
  (copy-file (format #f "~a/checkpoint-~6,'0d.scm" dir g2) (format #f "~a/checkpoint-~6,'0d.scm" middle g2))
  (let ((r (start-resume middle #:threads 2)))
    (test-assert "start-resume gives a live run" (live-run? r))
    (test-assert "which ends as resume does" (same-end? live-result (run-wait r)))))

(test-group "run-stop!"
  (let* ((r (apply start-evolve task (append '(#:generations 40) settings)))
         (g (run-pause! r))
         (status (run-status r))
         (result (run-stop! r)))
    (test-eq 'paused (assq-ref status 'state))
    (test-assert "the status estimates the time left" (real? (assq-ref status 'seconds-left)))
    (test-assert (result? result))
    (test-assert "stopped early" (not (result-complete? result)))
    (test-equal "at the boundary it was paused at" g (result-generation result))
    (test-eq 'finished (run-state r))))

(test-group "errors"
  (let ((c (condition-of (lambda () (start-evolve task #:pop 0 #:progress #f)))))
    (test-equal "a bad argument is raised by start-evolve itself" 'evomotion-usage-error (car c))
    (test-equal "start-evolve" (cadr c)))
  (test-equal 'evomotion-usage-error (car (condition-of (lambda () (run-edit! r #:mutation 0.2)))))
  (let ((r (apply start-evolve task (append '(#:generations 40) settings))))
    (run-pause! r)
    (test-equal 'evomotion-usage-error (car (condition-of (lambda () (run-edit! r #:mutation 2)))))
    (let ((c (condition-of (lambda () (run-edit! r #:tournament 2.5)))))
      (test-equal "a breeding option's edit is checked by the table, naming run-edit!" "run-edit!" (cadr c))
      (test-assert "and what the option accepts"
        (string-contains (condition-text c) "breeding option tournament must be an integer, not 2.5")))
    (test-equal 'evomotion-usage-error (car (condition-of (lambda () (run-edit! r #:fitness 'not-registered)))))
    (test-equal 'evomotion-usage-error (car (condition-of (lambda () (run-edit! r)))))
    (test-equal 'evomotion-usage-error (car (condition-of (lambda () (run-inject! r 'walker)))))
    (test-equal 'evomotion-usage-error (car (condition-of (lambda () (run-individual r 12)))))
    (test-equal "nothing invalid was queued" '() (assq-ref (run-status r) 'pending))
    (run-stop! r))
  (let ((c (condition-of (lambda () (start-resume (temp-file "no-such-run"))))))
    (test-equal "start-resume names itself" "start-resume" (cadr c)))
  (test-equal 'wrong-type-arg (car (condition-of (lambda () (run-status 'r)))))
  (test-equal 'evomotion-usage-error
    (car (condition-of (lambda () (evolve task #:progress #f #:pop 4 #:generations 2 #:edits '((1 mutation 7))))))))

(test-exit "live")
