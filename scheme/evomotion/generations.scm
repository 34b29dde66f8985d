;;; (evomotion generations): the loop evolve and resume share, over a run state (evomotion
;;; run-state) and its observers (evomotion observers). One generation (docs/scheme.md,
;;; "Evolve"):
;;;   1. evaluate: simulation tasks run the population in C++ worker threads with Guile mode
;;;      released; identical controllers (by hash, verified) are simulated once, and records of
;;;      the previous generation are reused (elites, clones). Expression tasks evaluate here.
;;;   2. fitness: the task's fitness and style points on this thread, with the phase of this
;;;      generation. An error in them stops the run with an evomotion-error naming the
;;;      generation and individual (the previous checkpoint stays intact); a value that is not
;;;      a finite real counts as the worst (-inf.0), is reported, and is never the best.
;;;   3. the history entry, the lineage and the hall of fame; then the observers' phases
;;;      after-evaluation (progress line, #:view), before-checkpoint (#:on-generation, a live
;;;      run's hook) and checkpoint (the writer, on a thread of its own while the next
;;;      generation is bred and evaluated);
;;;   4. breeding into the next generation (streams named by seed, generation and index), and
;;;      the constant tune of #:tune-every (evomotion tune-between).
(define-module (evomotion generations)
  #:use-module (evomotion primitives)
  #:use-module (evomotion errors)
  #:use-module (evomotion controllers)
  #:use-module (evomotion genomes)
  #:use-module (evomotion tasks)
  #:use-module (evomotion task-run)
  #:use-module (evomotion breeding)
  #:use-module (evomotion checkpoints)
  #:use-module (evomotion edits)
  #:use-module (evomotion lineage)
  #:use-module (evomotion result)
  #:use-module (evomotion statistics)
  #:use-module (evomotion scoring)
  #:use-module (evomotion progress)
  #:use-module (evomotion provenance)
  #:use-module (evomotion run-state)
  #:use-module (evomotion tune-between)
  #:use-module (evomotion mirror)
  #:use-module (evomotion steady-state)
  #:use-module (srfi srfi-1)
  #:use-module (srfi srfi-11)
  #:use-module (ice-9 format)
  #:export (run-loop
            finish-run
            breed-options
            generation-breed-options
            with-interrupts))

;;; Breeding options

(define (breed-options settings)
  "The breeding options alist of SETTINGS, as the primitives take them: #:limit 'dynamic is
a size limit at #:max-size (generation 0; see generation-breed-options for the others)."
  (let ((names (breed-option-names)))   ; once, not once per entry of SETTINGS
    (map (lambda (entry) (if (equal? entry '(limit . dynamic)) '(limit . size) entry))
         (filter (lambda (entry) (memq (car entry) names)) settings))))

(define (largest-genome-size controller)
  "The node count of CONTROLLER's largest genome."
  (apply max (map (lambda (dof) (genome-size (controller-genome controller dof)))
                  (controller-dofs controller))))

(define (dynamic-limit settings best)
  "The size limit #:limit 'dynamic breeds the next generation under, given the current
generation's BEST controller: the size of its largest genome, at least #:dynamic-min and at
most #:max-size (Silva & Costa's heavy dynamic limit, adapted: docs/evolution.md)."
  (min (assq-ref settings 'max-size)
       (max (or (assq-ref settings 'dynamic-min) 1) (largest-genome-size best))))

(define (generation-breed-options settings population entry)
  "The breeding options for the generation after the one of POPULATION, whose history ENTRY
names its best: breed-options, with #:limit 'dynamic's size limit set from that best."
  (let ((options (breed-options settings)))
    (if (eq? (assq-ref settings 'limit) 'dynamic)
        (cons (cons 'max-size (dynamic-limit settings (vector-ref population (assq-ref entry 'best-index))))
              (alist-delete 'max-size options))
        options)))

;;; The loop

(define* (run-loop run g population limit history settings origins #:optional (initial 0) #:key (steady #f))
  "Evolve RUN (a run state not started) from generation G, whose POPULATION, bred under the
size or depth LIMIT with ORIGINS (what %breed said of it; #f for generation 0), is not
evaluated yet, after the HISTORY entries so far, to the last generation of SETTINGS; the first
INITIAL individuals of generation 0 are seeds. With STEADY, (RECORDS FITNESS SAVED) of a
steady-state checkpoint of generation G (POPULATION's records, its fitness and the
checkpoint's (steady ...) datum), the steady state continues after G instead."
  (let* ((task (run-state-task run))
         (evaluator (task-evaluator task (run-state-threads run)))
         (settings (resolve-in-flight settings evaluator))
         (out (current-output-port)))
    (run-state-started! run evaluator out (and (run-state-progress? run) (progress-bar out))
                        (get-internal-real-time) g settings)
    (observe! run 'start)
    (dynamic-wind
      (lambda () #t)
      (lambda ()
        (if steady
            ;; resume: the checkpoint's population evaluated again (records are a pure function
            ;; of controller and task), for the rescoring at each generation's phase
            (let ((records (or (car steady) (task-run-population task evaluator population #f (lambda args #t))))
                  (fitness (cadr steady)))
              (if (not records)
                  (finish-run run settings history #f #f #t)
                  (begin
                    (run-state-scored! run g population fitness records (last history) history settings
                                       (get-internal-real-time))
                    (run-steady run g population records history settings (caddr steady) finish-run))))
            (loop-generations run g population limit history settings origins initial)))
      ;; left by an error too: the checkpoint being written is complete first
      (lambda () (observe! run 'unwind)))))

(define (loop-generations run first-g first-population first-limit first-history first-settings first-origins initial)
  "run-loop's generations."
  (let ((task (run-state-task run)) (lineage (run-state-lineage run))
        (seed (assq-ref first-settings 'seed)) (generations (assq-ref first-settings 'generations)))
    (let next ((g first-g) (pop0 first-population) (limit first-limit) (history0 first-history)
               (settings first-settings) (origins first-origins) (scored? #f))
      (let* ((clock (get-internal-real-time))
             ;; edits: controllers injected at g; #:mirror: the left twins rewritten
             (pop (mirror-population settings (inject-at task settings g pop0)))
             (scorer (make-scorer (task-at task settings g) g generations (vector-length pop)))
             (records (evaluate-population task (run-state-evaluator run) pop (run-state-bar run) scorer)))
        (if (not records)
            (finish-run run settings history0 scored? #f #t)
            (let-values (((fitness terms phase invalid) (scorer-results scorer records g)))
              (let* ((entry (with-islands (tune-entry (with-edits (generation-entry g pop fitness terms phase invalid limit records
                                                                                    origins)
                                                                  settings g pop)
                                                      origins)
                                          settings fitness))
                     (history (append history0 (list entry))))
                (lineage-add! lineage g origins fitness initial (injected-slots settings g (vector-length pop)))
                (update-champion! run g entry pop fitness task settings lineage)
                (run-state-scored! run g pop fitness records entry history settings clock)
                (observe! run 'after-evaluation)
                (observe! run 'before-checkpoint)
                (observe! run 'checkpoint)
                (let ((settings (run-state-settings run)))
                  (cond ((>= (+ g 1) generations) (finish-run run settings history #t #t #f))
                        ((%interrupted?) (finish-run run settings history #t #f #t))
                        ((run-state-stop? run) (finish-run run settings history #t #f #f))
                        ((steady-state-settings? settings)
                         (run-steady run g pop records history settings #f finish-run))
                        (else
                         (let ((options (generation-breed-options (settings-at settings (+ g 1)) pop entry)))
                           (call-with-values (lambda () (%breed seed g pop fitness options))
                             (lambda (children counts origins)
                               (let ((tuned (tune-into task settings g pop entry children origins
                                                       (run-state-threads run) (run-state-progress? run))))
                                 (if (not tuned)
                                     (finish-run run settings history #t #f #t)
                                     (next (+ g 1) (car tuned) (assq-ref options 'max-size) history
                                           settings (cdr tuned) #t))))))))))))))))

(define (mirror-population settings pop)
  "POP with every controller mirrored (mirror-controller: each left DOF its right twin's mirror
image) when SETTINGS have #:mirror #t; POP itself otherwise."
  (if (assq-ref settings 'mirror)
      (list->vector (map mirror-controller (vector->list pop)))
      pop))

;;; The history entry's additions

(define (with-islands entry settings fitness)
  "The history ENTRY with (island-best F ...) and (island-mean F ...) added, each island's best
and mean valid fitness in island order (-inf.0 and 0.0 for an island with none), when SETTINGS
run the island model (#:islands > 1); ENTRY itself otherwise."
  (let ((islands (or (assq-ref settings 'islands) 1)))
    (if (= islands 1)
        entry
        (let* ((size (quotient (vector-length fitness) islands))
               (valid (map (lambda (j)
                             (filter valid-fitness? (map (lambda (i) (vector-ref fitness (+ (* j size) i))) (iota size))))
                           (iota islands))))
          (append entry
                  `((island-best . ,(map (lambda (v) (if (null? v) -inf.0 (exact->inexact (apply max v)))) valid))
                    (island-mean . ,(map (lambda (v) (if (null? v) 0.0 (exact->inexact (/ (apply + v) (length v)))))
                                         valid))))))))

(define (injected-slots settings g n)
  "The slots of a population of N that edits of SETTINGS inject into at generation G."
  (let ((k (count (lambda (e) (eq? (car e) 'inject)) (edits-at settings g))))
    (map (lambda (j) (- n 1 j)) (iota (min k n)))))

(define (with-edits entry settings g pop)
  "The history ENTRY of generation G (population POP) with (edits (KEY VALUE) ...) added when
edits of SETTINGS take effect at G, an injected controller as (inject SLOT HASH); ENTRY itself
otherwise."
  (let ((edits (edits-at settings g)) (n (vector-length pop)))
    (if (null? edits)
        entry
        (append entry
                `((edits . ,(let loop ((edits edits) (k 0))
                              (cond ((null? edits) '())
                                    ((eq? (caar edits) 'inject)
                                     (cons (if (< k n) (list 'inject (- n 1 k) (controller-hash (vector-ref pop (- n 1 k))))
                                               '(inject dropped))
                                           (loop (cdr edits) (+ k 1))))
                                    (else (cons (car edits) (loop (cdr edits) k)))))))))))

;;; The end

(define (finish-run run settings history scored? complete? interrupted?)
  "The result of RUN with SETTINGS and HISTORY: its last scored generation is the one its
state holds when SCORED?, else none (nothing was evaluated in this call)."
  (observe! run 'end)
  (let ()
    (when interrupted?
      ;; On its own line: the in-generation bar (or the terminal's ^C) may be on this one.
      (when (false-if-exception (isatty? (current-output-port))) (newline))
      (format #t "interrupted: stopped~a~a~%"
              (if scored? (format #f " after generation ~a" (run-state-generation run)) " before the first generation finished")
              (let ((dir (run-state-checkpoint-dir run)))
                (cond ((not dir) "")
                      ;; before the first checkpoint (Ctrl-C in generation 0) there is nothing to keep
                      ((null? (checkpoint-files dir)) (format #f "; no checkpoint was written in ~a (nothing to resume)" dir))
                      (else (format #f "; checkpoints kept in ~a (continue with (resume ~s))" dir dir)))))
      ;; Ctrl-C outside a REPL (a script, -c, piped input, --config) ends the program here, after
      ;; the checkpoint, with the shell's status for SIGINT; in the REPL (and for
      ;; interrupt-evolution) evolve returns the interrupted result.
      (when (and (%interrupt-signalled?) (batch-mode?))
        (force-output (current-output-port))
        (exit 130)))
    (let ((task (run-state-task run)))
      (if (not scored?)
          (make-result task settings #f #f #f history #f #f #f '() #f interrupted? #f #f)
          (let* ((pop (run-state-population run)) (fitness (run-state-fitness run)) (entry (run-state-entry run))
                 (best-run (vector-ref (run-state-records run) (assq-ref entry 'best-index))))
            (make-result task settings (run-state-generation run) pop fitness history
                         (best-controller pop fitness entry task settings (run-state-lineage run))
                         (assq-ref entry 'best) best-run (assq-ref entry 'terms)
                         complete? interrupted?
                         (let ((champ (run-state-champion run))) (and champ (caddr champ)))
                         (let ((champ (run-state-champion run))) (and champ (car champ)))))))))

(define (with-interrupts thunk)
  "Call THUNK with SIGINT caught as a flag (restored afterwards). A live run (start-evolve)
leaves SIGINT to the REPL: run-stop! stops it."
  (if (current-live-hook)
      (thunk)
      (let ((once ((@@ (evomotion errors) reentry-guard) "evolve or resume")))
        (dynamic-wind (lambda () (once) (%catch-interrupts #t)) thunk (lambda () (%catch-interrupts #f))))))
