;;; (evomotion evolve): the evolution loop: evolve, resume and the loop they share. Its parts are
;;; modules of their own, whose public names this module re-exports: the result record and its
;;; files (evomotion result), the statistics of a generation (evomotion statistics), scoring
;;; and fitness errors (evomotion scoring), the progress display and the #:view hook
;;; (evomotion progress), the metadata of the best and replay (evomotion provenance).
;;;
;;; One generation (docs/scheme.md, "Evolve"):
;;;   1. evaluate: simulation tasks run the population in C++ worker threads with Guile mode
;;;      released; identical controllers (by hash, verified) are simulated once, and records of
;;;      the previous generation are reused (elites, clones). Expression tasks evaluate here.
;;;   2. fitness: the task's fitness and style points on this thread, with the phase of this
;;;      generation. An error in them stops the run with an evomotion-error naming the
;;;      generation and individual (the previous checkpoint stays intact); a value that is not
;;;      a finite real counts as the worst (-inf.0), is reported, and is never the best.
;;;   3. statistics, a progress line on (current-output-port), the #:on-generation hook;
;;;   4. the checkpoint, if #:checkpoint DIR, written by a thread of its own while the next
;;;      generation is bred and evaluated (checkpoint-writer-start!, (evomotion checkpoints));
;;;   5. breeding into the next generation (streams named by seed, generation and index).
;;; Ctrl-C (SIGINT) during evolve sets a flag, checked between chunks of evaluations and
;;; between generations: the run stops cleanly at that boundary, keeping the last checkpoint.
;;; In the REPL evolve then returns the result so far (result-interrupted? is #t); outside it
;;; (a script, -c, piped input) the program exits with status 130. A second Ctrl-C restores the
;;; previous SIGINT behaviour. interrupt-evolution stops a run the same way but always returns.
(define-module (evomotion evolve)
  #:use-module (evomotion primitives)
  #:use-module (evomotion errors)
  #:use-module (evomotion operators)
  #:use-module (evomotion controllers)
  #:use-module (evomotion genomes)
  #:use-module (evomotion tasks)
  #:use-module (evomotion breeding)
  #:use-module (evomotion checkpoints)
  #:use-module (evomotion edits)
  #:use-module (evomotion lineage)
  #:use-module (evomotion result)
  #:use-module (evomotion statistics)
  #:use-module (evomotion scoring)
  #:use-module (evomotion progress)
  #:use-module (evomotion provenance)
  #:use-module (evomotion tune)
  #:use-module (srfi srfi-1)
  #:use-module (srfi srfi-9)
  #:use-module (srfi srfi-11)
  #:use-module (ice-9 format)
  #:use-module (ice-9 threads)
  #:use-module (ice-9 exceptions)
  #:export (evolve
            resume
            interrupt-evolution)
  #:re-export (controller-intron-share
               result?
               result-best
               result-best-fitness
               result-best-run
               result-best-terms
               result-best-ever
               result-best-ever-fitness
               result-history
               result-population
               result-fitness
               result-generation
               result-complete?
               result-interrupted?
               result-task
               result-settings
               history->tsv
               write-stats
               write-result
               print-written
               replay
               controller-task
               stored-task-settings
               fitness-error?
               fitness-error-generation
               fitness-error-index))

;;; Interrupts and settings

(define (interrupt-evolution)
  "Ask the running evolve (or resume) to stop at its next evaluation boundary, as Ctrl-C does:
it returns its result so far, with result-interrupted? true, and keeps its last checkpoint
(unlike Ctrl-C in a script, it never exits the program). Callable from an #:on-generation
hook or another thread."
  (%raise-interrupt))

(define setting-keys
  ;; A run's settings: pop, generations, seed, the breeding options (one table, in C++),
  ;; dynamic-min, and tune-every and tune-evaluations (recorded only when #:tune-every is given).
  `(pop generations seed ,@(breed-option-names) dynamic-min tune-every tune-evaluations))

(define breeding-keys
  ;; The evolve keywords a #:breeding preset may set (thesis-breeding): the breeding options
  ;; and dynamic-min.
  `(,@(breed-option-names) dynamic-min))

(define (breed-options settings)
  "The breeding options alist of SETTINGS, as the primitives take them: #:limit 'dynamic is
a size limit at #:max-size (generation 0; see generation-breed-options for the others)."
  (map (lambda (entry) (if (equal? entry '(limit . dynamic)) '(limit . size) entry))
       (filter (lambda (entry) (memq (car entry) (breed-option-names))) settings)))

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

(define-record-type <loop>
  ;; What one call of the loop keeps fixed: the task, where and how it reports, the lineage
  ;; table it fills; and the checkpoint being written, if one is.
  (%make-loop task checkpoint-dir keep threads on-generation progress? view lineage writer champion out)
  loop?
  (task loop-task)                      ; the task evolved
  (checkpoint-dir loop-checkpoint-dir)  ; #:checkpoint DIR, or #f
  (keep loop-keep)                      ; the newest checkpoints kept
  (threads loop-threads)                ; #:threads
  (on-generation loop-on-generation)    ; #:on-generation, or #f
  (progress? loop-progress?)            ; #t: progress lines
  (view loop-view)                      ; (VIEW BEST TASK G FITNESS TERMS), or #f (#:view)
  (lineage loop-lineage)                ; the run's lineage table
  (writer loop-writer)                  ; the background writer of its checkpoints
  (champion loop-champion set-loop-champion!) ; the hall of fame: #f or (KEY GENERATION CONTROLLER)
  (out loop-out))                       ; #:out DIR, or #f: recorded in each checkpoint

(define* (make-loop task checkpoint-dir keep threads on-generation progress? view lineage #:optional (champion #f) (out #f))
  (%make-loop task checkpoint-dir keep threads on-generation progress? view lineage (make-checkpoint-writer)
              champion out))

(define (full-path path)
  "PATH made absolute, symbolic links resolved when it exists."
  (or (false-if-exception (canonicalize-path path))
      (if (absolute-file-name? path) path (string-append (getcwd) "/" path))))

(define (relative-path from to)
  "The path of directory TO relative to directory FROM (both absolute): \"..\" for FROM's
parent, \"../out\" for a sibling, \".\" for FROM itself."
  (let loop ((a (filter (lambda (c) (not (string-null? c))) (string-split from #\/)))
             (b (filter (lambda (c) (not (string-null? c))) (string-split to #\/))))
    (if (and (pair? a) (pair? b) (string=? (car a) (car b)))
        (loop (cdr a) (cdr b))
        (let ((parts (append (map (lambda (x) "..") a) b)))
          (if (null? parts) "." (string-join parts "/"))))))

(define (recorded-out out checkpoint-dir)
  "What a checkpoint in CHECKPOINT-DIR records of the run's #:out OUT: its path relative to
CHECKPOINT-DIR (\"..\" for a script's OUT/checkpoints), so that a run folder moved elsewhere
(or a run and its rerun in other folders) records the same; #f when there is no OUT."
  (and out (relative-path (full-path checkpoint-dir) (full-path out))))

(define (out-of-checkpoint header dir)
  "The #:out directory checkpoint HEADER records, relative to DIR, the checkpoint directory
it is resumed from; #f when it records none."
  (let ((recorded (assq-ref header 'out)))
    (and (string? recorded) (not (string-null? recorded))
         (if (absolute-file-name? recorded) recorded (string-append dir "/" recorded)))))

;;; The hall of fame (result-best-ever): the best of the generations' bests, compared at full
;;; style points (phase 1), since an earlier generation's fitness, scored at a lower phase, is
;;; not comparable with a later one's; a key only the generation's best has (its terms are kept).

(define (champion-key entry)
  "The fitness the best of history ENTRY would have at phase 1, or #f for an invalid one."
  (let ((f (assq-ref entry 'best)) (p (assq-ref entry 'phase)) (terms (or (assq-ref entry 'terms) '())))
    (and (valid-fitness? f) (real? p) (every (lambda (t) (real? (cdr t))) terms)
         (exact->inexact (+ f (* (- 1 p) (apply + (map cdr terms))))))))

(define (update-champion! lp g entry pop fitness task settings lineage)
  "Make the best of generation G (history ENTRY) LP's champion if its phase-1 fitness beats it."
  (let ((key (champion-key entry)) (champ (loop-champion lp)))
    (when (and key (or (not champ) (> key (car champ))))
      (set-loop-champion! lp (list key g (best-controller pop fitness entry task settings lineage))))))

(define (champion->datum champ)
  "The checkpoint form's value of a champion: (KEY GENERATION CONTROLLER-TEXT)."
  (and champ (list (car champ) (cadr champ) (controller->string (caddr champ)))))

(define (datum->champion datum task file)
  "The champion of a checkpoint's (champion ...) form, or #f (none, or a checkpoint without one)."
  (and (list? datum) (= (length datum) 3) (real? (car datum)) (string? (caddr datum))
       (list (car datum) (cadr datum) (%string->controller (caddr datum) (task-operators task) file))))

(define-record-type <scored>
  ;; One scored generation: what the result of a run ending there is made of.
  (make-scored generation population fitness best-run entry)
  scored?
  (generation scored-generation)        ; its number
  (population scored-population)        ; a vector of controllers
  (fitness scored-fitness)              ; a vector of fitness values (-inf.0 for invalid ones)
  (best-run scored-best-run)            ; the best's run record (expression tasks: its value)
  (entry scored-entry))                 ; its history entry

(define-record-type <position>
  ;; Where the loop is: the next generation to evaluate and what it carries over.
  (make-position generation population limit history settings origins last)
  position?
  (generation position-generation)      ; the generation to evaluate next
  (population position-population)      ; its population, not evaluated yet
  (limit position-limit)                ; the size or depth limit it was bred under
  (history position-history)            ; the history entries so far, oldest first
  (settings position-settings)          ; the run's settings (with the live edits made so far)
  (origins position-origins)            ; what %breed said of the population (#f: generation 0)
  (last position-last))                 ; the last scored generation, or #f

(define (view-hook view? task)
  "The #:view hook of the loop for TASK: the installed generation view (set-generation-view!,
installed by (evomotion viewer), loaded here on first use) when VIEW? and TASK simulates, else #f."
  (and view? (task-def task)
       (or (generation-view)
           (begin (resolve-interface '(evomotion viewer)) (generation-view)))))

(define* (run-loop lp start #:optional (initial 0))
  "Evolve from position START (its generation not evaluated yet) to the last generation, as
loop LP says; the first INITIAL individuals of generation 0 are seeds."
  (let* ((task (loop-task lp))
         (generations (assq-ref (position-settings start) 'generations))
         (seed (assq-ref (position-settings start) 'seed))
         (first (position-generation start))
         (evaluator (and (task-def task) (%make-evaluator (task-def task) (loop-threads lp))))
         (out (current-output-port))
         (bar (and (loop-progress? lp) (progress-bar out)))
         (lineage (loop-lineage lp))
         (begun (get-internal-real-time)))
    (let ((live (current-live-hook))) (when live (live 'start task (position-settings start) first)))
    (dynamic-wind
      (lambda () #t)
      (lambda () (loop-generations lp task generations seed evaluator out bar lineage begun first initial start))
      ;; left by an error too: the checkpoint being written is complete first
      (lambda () (checkpoint-writer-close! (loop-writer lp))))))

(define (loop-generations lp task generations seed evaluator out bar lineage begun first initial start)
  "run-loop's generations, from position START."
  (let next ((at start))
    (let* ((g (position-generation at))
           (settings (position-settings at))
           (clock (get-internal-real-time))
           (pop (inject-at task settings g (position-population at))) ; edits: controllers injected at g
           (scorer (make-scorer (task-at task settings g) g generations (vector-length pop)))
           (records (evaluate-population task evaluator pop bar scorer)))
      (if (not records)
          (finish lp settings (position-last at) (position-history at) #f #t)
          (let-values (((fitness terms phase invalid) (scorer-results scorer records g)))
            (let* ((entry (with-islands (tune-entry (with-edits (generation-entry g pop fitness terms phase invalid (position-limit at) records
                                                                          (position-origins at))
                                                              settings g pop)
                                                  (position-origins at))
                                      settings fitness))
                   (history (append (position-history at) (list entry)))
                   (best (assq-ref entry 'best-index))
                   (_ (lineage-add! lineage g (position-origins at) fitness initial
                                    (injected-slots settings g (vector-length pop))))
                   (scored (make-scored g pop fitness (vector-ref records best) entry))
                   (_ (update-champion! lp g entry pop fitness task settings lineage)))
              (when (loop-progress? lp)
                (progress-line entry history
                               (/ (- (get-internal-real-time) clock) 1.0 internal-time-units-per-second) out
                               generations (eta g first generations begun)
                               #:summary (let ((summarise (task-summary task)))
                                           (and summarise (summarise (vector-ref records best))))))
              (when (loop-view lp)
                ((loop-view lp) (best-controller pop fitness entry task settings lineage) task
                 g (assq-ref entry 'best) (assq-ref entry 'terms)))
              (let* ((hook (and (loop-on-generation lp) (call-on-generation (loop-on-generation lp) entry pop)))
                     (live ((or (current-live-hook) (lambda args '())) 'generation g pop fitness entry))
                     (settings (if (pair? live) (settings-with-edits settings (map (lambda (e) (cons (+ g 1) e)) live))
                                   settings)))
                (when (loop-checkpoint-dir lp)
                  (let ((ancestry (lineage-records lineage))
                        (champion (champion->datum (loop-champion lp)))
                        (figure (figure-text task))
                        (ops (and (task-def task) (operator-set-names (task-operators task))))
                        (out (recorded-out (loop-out lp) (loop-checkpoint-dir lp))))
                    (checkpoint-writer-start!
                     (loop-writer lp) (lambda ()
                          (write-checkpoint (loop-checkpoint-dir lp) #:task-name (task-name task)
                                            #:task-settings (task-settings task) #:creature-form figure
                                            #:operators ops #:out out #:settings settings
                                            #:generation g #:fitness fitness #:history history
                                            #:population pop #:keep (loop-keep lp) #:lineage ancestry
                                            #:champion champion)))))
                (cond ((>= (+ g 1) generations) (finish lp settings scored history #t #f))
                      ((%interrupted?) (finish lp settings scored history #f #t))
                      ((or (eq? hook 'stop) (eq? live 'stop)) (finish lp settings scored history #f #f))
                      (else
                       (let ((options (generation-breed-options (settings-at settings (+ g 1)) pop entry)))
                         (call-with-values (lambda () (%breed seed g pop fitness options))
                           (lambda (children counts origins)
                             (let ((tuned (tune-into task settings g pop entry children origins (loop-threads lp)
                                                     (loop-progress? lp))))
                               (if (not tuned)
                                   (finish lp settings scored history #f #t)
                                   (next (make-position (+ g 1) (car tuned) (assq-ref options 'max-size) history
                                                        settings (cdr tuned) scored))))))))))))))))

;;; Constant tuning between generations (#:tune-every K; docs/tuning-constants.md): the best of
;;; generation G, when G + 1 is a multiple of K, is tuned (tune-search) and replaces slot 0 of
;;; generation G + 1 (the first elite's, a copy of that best when #:elitism >= 1). The tune is
;;; a pure function of the population, the run's seed and G: its seed is (%tune-seed SEED G),
;;; its phase generation G + 1's, so a resumed run repeats it exactly.

;; tune's search without its interrupt handling (the loop's own) and without the metadata of
;; a tuned controller (a population member carries none).
(define tune-search (@@ (evomotion tune) tune-search))

(define (tune-into task settings g pop entry children origins threads progress?)
  "(CHILDREN . ORIGINS), the population bred from generation G (POP, whose history ENTRY names
its best) and what %breed said of it, with the tune of #:tune-every in slot 0 when it is due
after G; #f if Ctrl-C (or interrupt-evolution) stopped the tune. Slot 0's origin becomes
#(tuned BEST -1 0 0 0 0 REPORT), REPORT the alist tune-entry adds to the history entry of
generation G + 1 (lineage-add! reads the first seven fields)."
  (let ((k (assq-ref settings 'tune-every)))
    (if (not (and k (zero? (modulo (+ g 1) k))))
        (cons children origins)
        (let* ((best-index (assq-ref entry 'best-index))
               (best (vector-ref pop best-index))
               (t (task-at task settings (+ g 1)))
               (n (length (controller-constants best)))
               (budget (assq-ref settings 'tune-evaluations))
               (lam (and (> n 0) (assq-ref (cmaes-parameters n) 'lambda))))
          (cond ((not lam)
                 (when progress? (format #t "tune after generation ~a: the best has no constants: not tuned~%" g))
                 (cons children origins))
                ((< budget (+ 1 lam))
                 (when progress?
                   (format #t "tune after generation ~a: ~a evaluations cannot tune the best's ~a constants (at least ~a): not tuned~%"
                           g budget n (+ 1 lam)))
                 (cons children origins))
                (else
                 (let-values (((tuned record)
                               (tune-search best t #:evaluations budget #:seed (%tune-seed (assq-ref settings 'seed) g)
                                            #:sigma 0.2 #:sigma-scale 'relative #:sigma-floor 0.1 #:popsize 0
                                            #:bounds #f #:target #f #:stagnation #t
                                            #:phase ((task-phase t) (+ g 1) (assq-ref settings 'generations))
                                            #:threads threads #:progress #f)))
                   (cond ((eq? (tuning-stop record) 'interrupted) #f)
                         (else
                          (when progress?
                            (format #t "tune after generation ~a: ~a constants, ~a -> ~a in ~a evaluations (~a)~%"
                                    g n (tuning-start-fitness record) (tuning-fitness record)
                                    (tuning-evaluations record) (tuning-stop record)))
                          (let ((v (vector-copy children)) (os (vector-copy origins)))
                            (vector-set! v 0 tuned)
                            (vector-set! os 0 (vector 'tuned best-index -1 0 0 0 0
                                                      `((from . ,(tuning-start-fitness record))
                                                        (to . ,(tuning-fitness record))
                                                        (constants . ,n)
                                                        (evaluations . ,(tuning-evaluations record))
                                                        (stop . ,(tuning-stop record)))))
                            (cons v os)))))))))))

(define (tune-entry entry origins)
  "ENTRY with (tune (from . F) (to . F) (constants . N) (evaluations . N) (stop . WHY)) added
when slot 0 of the population ORIGINS describes holds a tuned controller (tune-into)."
  (let ((o (and origins (vector-ref origins 0))))
    (if (and o (= (vector-length o) 8) (eq? (vector-ref o 0) 'tuned))
        (append entry `((tune . ,(vector-ref o 7))))
        entry)))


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

(define (call-on-generation hook entry population)
  "Call the #:on-generation HOOK with the history ENTRY, and with the generation's POPULATION
vector too when HOOK takes two arguments."
  (let ((arity (procedure-minimum-arity hook)))
    (if (and arity (or (>= (car arity) 2) (and (< (car arity) 2) (>= (+ (car arity) (cadr arity)) 2))))
        (hook entry population)
        (hook entry))))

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

(define (finish lp settings scored history complete? interrupted?)
  "The result of a run of loop LP whose last scored generation is SCORED, or #f when nothing
was evaluated."
  (checkpoint-writer-await! (loop-writer lp))
  (when interrupted?
    ;; On its own line: the in-generation bar (or the terminal's ^C) may be on this one.
    (when (false-if-exception (isatty? (current-output-port))) (newline))
    (format #t "interrupted: stopped~a~a~%"
            (if scored (format #f " after generation ~a" (scored-generation scored)) " before the first generation finished")
            (let ((dir (loop-checkpoint-dir lp)))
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
  (let ((task (loop-task lp)))
    (if (not scored)
        (make-result task settings #f #f #f history #f #f #f '() #f interrupted? #f #f)
        (let ((pop (scored-population scored)) (fitness (scored-fitness scored)) (entry (scored-entry scored)))
          (make-result task settings (scored-generation scored) pop fitness history
                       (best-controller pop fitness entry task settings (loop-lineage lp))
                       (assq-ref entry 'best) (scored-best-run scored) (assq-ref entry 'terms)
                       complete? interrupted?
                       (let ((champ (loop-champion lp))) (and champ (caddr champ)))
                       (let ((champ (loop-champion lp))) (and champ (car champ))))))))

(define (with-interrupts thunk)
  "Call THUNK with SIGINT caught as a flag (restored afterwards). A live run (start-evolve)
leaves SIGINT to the REPL: run-stop! stops it."
  (if (current-live-hook)
      (thunk)
      (let ((once ((@@ (evomotion errors) reentry-guard) "evolve or resume")))
        (dynamic-wind (lambda () (once) (%catch-interrupts #t)) thunk (lambda () (%catch-interrupts #f))))))

;;; evolve

(define (check-seeds task seeds)
  "Raise a usage error unless every controller in SEEDS fits TASK."
  (require-argument "evolve" (list? seeds) "#:seeds must be a list of controllers" seeds)
  (for-each (lambda (c)
              (unless (controller? c) (raise-usage-error "evolve" "#:seeds must be controllers, not ~s" c))
              (unless (equal? (controller-dofs c) (task-dofs task))
                (raise-usage-error "evolve" "seed controller DOFs ~s differ from the task's ~s"
                                   (controller-dofs c) (task-dofs task)))
              ;; A seed whose genomes use only the task's primitives is re-read over the task's
              ;; set (initial-population); one using a primitive the task lacks is refused.
              (let ((extra (lset-difference eq? (controller-primitives c)
                                            (operator-set-names (task-operators task)))))
                (unless (null? extra)
                  (raise-usage-error "evolve" "a seed controller uses ~a, which the task's operators do not have: the seed's operators are ~a, the task's ~a"
                                     extra (operator-set-names (controller-operators c))
                                     (operator-set-names (task-operators task))))))
            seeds))

(define (controller-primitives c)
  "The primitive names C's genomes use, in the order of C's operator set."
  (let ((used (make-hash-table)))
    (for-each (lambda (d)
                (let walk ((x (with-input-from-string (genome->string (controller-genome c d)) read)))
                  (when (pair? x)
                    (hashq-set! used (car x) #t)
                    (for-each walk (cdr x)))))
              (controller-dofs c))
    (filter (lambda (name) (hashq-ref used name)) (operator-set-names (controller-operators c)))))

(define (over-task-operators c task)
  "The seed C with its genomes re-read over TASK's operator set (C's primitives being among
the task's, check-seeds): its genomes unchanged, its operator set the task's."
  (if (operator-set=? (controller-operators c) (task-operators task))
      c
      (make-controller (map (lambda (d) (cons d (string->genome (genome->string (controller-genome c d))
                                                                (task-operators task))))
                            (controller-dofs c))
                       #:creature (controller-creature c))))

(define (check-edits subr edits)
  "Raise a usage error in SUBR unless EDITS is a list of run edits (GENERATION KEY VALUE)."
  (unless (list? edits) (raise-usage-error subr "#:edits must be a list of (GENERATION KEY VALUE), not ~s" edits))
  (for-each (lambda (e)
              (unless (and (list? e) (= (length e) 3) (integer? (car e)) (exact? (car e)) (>= (car e) 0))
                (raise-usage-error subr "an edit must be (GENERATION KEY VALUE) with GENERATION >= 0, not ~s" e))
              (check-edit subr (cadr e) (caddr e) (format #f "the edit at generation ~a: " (car e))))
            edits))

(define (initial-population task settings seeds)
  "Generation 0: the SEEDS (re-read over the task's operator set), then random individuals
SEEDS .. POP-1, individual i drawn from the stream (seed, 0, i, Init). Under residual control
(the task setting control residual, track-task #:residual #t) each random genome T is drawn
within the limits less 3 nodes (2 levels) and wrapped as (* 0.1 (sin T)): corrections within
0.1 rad of the clip, near zero."
  (let* ((n (assq-ref settings 'pop))
         (k (min n (length seeds)))
         (draw (if (and (task-def task) (eq? (assq-ref (task-settings task) 'control) 'residual))
                   %random-residual-controllers
                   %random-controllers))
         (random (draw (assq-ref settings 'seed) k (- n k) (task-dofs task)
                       (task-operators task) (task-creature-name task)
                       (breed-options settings))))
    (list->vector
     (append (map (lambda (c) (%controller-with-meta (over-task-operators c task) '()))
                  (take seeds k))
             (vector->list random)))))

(define (check-breeding subr breeding)
  "Raise a usage error of SUBR unless BREEDING is an alist of (KEY . VALUE) over breeding-keys."
  (require-argument subr (and (list? breeding) (every pair? breeding))
                    "#:breeding must be an alist of evolve keywords and values, such as thesis-breeding" breeding)
  (for-each (lambda (entry)
              (require-argument subr (memq (car entry) breeding-keys)
                                (format #f "#:breeding: ~s is not a breeding keyword (~a)" (car entry)
                                        (string-join (map symbol->string breeding-keys) " "))
                                entry))
            breeding))

(define*/checked-also (evolve task #:key (pop 500) (generations 50) (seed 1) (threads 0)
                 ;; Besides these, every breeding option of the one table (interp/breed_spec.cpp:
                 ;; breed-option-names, defaults from C++'s BreedOptions) is a keyword.
                 (dynamic-min 20) (breeding '())
                 (seeds '()) (checkpoint #f) (keep 3) (on-generation #f) (out #f) (progress #t)
                 (view #f) (overwrite #f) (edits '()) (tune-every #f) (tune-evaluations 200)
                 #:allow-other-keys #:rest keywords)
  (lambda () (map symbol->keyword (breed-option-names)))
  "Evolve controllers for TASK and return a result (result-best, result-best-fitness,
result-history, ...). #:pop individuals (default 500) for #:generations generations
(default 50) from #:seed (1); #:threads simulation workers (0, the default: one per core;
results do not depend on it); breeding by #:selection ('tournament of #:tournament 10, or
'roulette), #:crossover 0.9 and #:mutation 0.1 rates, #:elitism 1 best copied, size
(#:limit 'size) or depth ('depth) limit #:max-size 200, or 'dynamic: a size limit
that follows the size of each generation's best (its largest genome, at least #:dynamic-min,
at most #:max-size; Silva & Costa 2005, docs/evolution.md), oversized children handled by
#:oversize ('mixed, the default, evomotion's per-genome coin between 'koza, the parent's genome
for the oversized DOF, and 'regenerate, a fresh genome; 'koza-child, Koza's whole child
replaced by a copy of its parent, thesis 5.5), #:mutation-scope ('genome: the rate per DOF
genome of every bred child, the default; 'child: per child of crossover, one genome), the 10%
buffer a share of the limit (#:buffer-of 'limit) or of the current size ('current, 4.0.4.4);
#:crossover-dofs 'all (every DOF genome of a pair crossed, the default) or k: k of them, drawn
from the pair's breeding stream; #:crossover-point 'koza (Koza's 90/10 internal-node bias, the
default) or 'uniform (any node, 3.0.3.2's \"a random element\");
#:islands N (default 1, one population) splits the #:pop individuals into N equal islands
(N must divide #:pop), each bred apart with #:elitism and tournaments of its own; after every
#:migration-every 5 generations each island's worst #:migrants 5 are replaced by the best of
its source islands, by #:topology 'ring (island j receives from j - 1), 'random (a ring in an
order drawn from #:seed at each migration) or 'full (the best of all the others); the result
depends on N, never on threads or ranks, and stats.tsv gains island-best and island-mean
(docs/evolution.md, \"Islands\");
#:breeding an alist of these keywords' values, such as thesis-breeding, for those not given
(evolve thesis-walk-task #:breeding thesis-breeding); generation 0 by ramped
half-and-half over depths #:init-min 2 .. #:init-max 6, after the controllers in #:seeds.
#:checkpoint DIR writes a checkpoint per generation (the newest #:keep 3 kept; see resume) into
a directory that holds no checkpoints yet, which the run locks while it runs; #:overwrite #t
replaces the checkpoints already there (deleted once the new run has written its first).
#:on-generation is called with each generation's history entry (and its population, a vector
of controllers, when it takes two arguments); returning 'stop ends the run. #:out DIR writes best.gp, best.bvh and best.glb (simulation tasks), stats.tsv,
fitness.svg, run.scm and the run report report.html at the end. #:progress #f silences the
progress lines. Ctrl-C stops the run after the current evaluations, keeping the checkpoint: in
the REPL evolve returns the result so far (result-interrupted?), in a script the program exits
with status 130. #:view #t shows each generation's best in the live viewer window (show-now) while the
run goes on; closing the window does not stop the run. #:edits is a list of run edits
((GENERATION KEY VALUE) ...), as a live run records them (run-edits; docs/laboratory.md, \"Live
runs\"), applied at their generations: the replay of a run steered live. #:tune-every K tunes
the constants of the best of every K-th generation by CMA-ES (tune, at most #:tune-evaluations
200 evaluations each, scored at the next generation's phase) and puts the tuned controller in
slot 0 of the next generation, the first elite's (docs/tuning-constants.md)."
  ;; Every argument is checked before any work (docs/scheme.md, "Conditions").
  (require-argument "evolve" (task? task) "the first argument must be a task" task)
  (check-breeding "evolve" breeding)
  (let* ((given (lambda (key)
                  ;; a keyword given to evolve wins over the #:breeding preset, which wins over
                  ;; the default
                  (let loop ((rest keywords))
                    (cond ((or (null? rest) (null? (cdr rest))) (assq key breeding))
                          ((eq? (car rest) (symbol->keyword key)) (cons key (cadr rest)))
                          (else (loop (cddr rest)))))))
         (options (map (lambda (key) (or (given key) (cons key (breed-option-default key)))) (breed-option-names)))
         (dynamic-min (let ((entry (given 'dynamic-min))) (if entry (cdr entry) dynamic-min)))
         (option (lambda (key) (assq-ref options key)))
         (limit (option 'limit)))
  (check-evolve-arguments pop generations seed dynamic-min)
  ;; the table's one validation (interp's validate(BreedOptions)), then what relates an option
  ;; to the population or the task
  (check-breeding-options "evolve" options "")
  (check-option-relations task pop options)
  (check-run-arguments "evolve" threads on-generation out progress keep view)
  (require-argument "evolve" (boolean? overwrite) "#:overwrite must be #t or #f" overwrite)
  (when checkpoint (check-checkpoint-directory checkpoint "evolve" "#:checkpoint"))
  (check-task-name "evolve" task)
  (check-seeds task seeds)
  (check-edits "evolve" edits)
  (require-argument "evolve" (or (not tune-every) (exact-in? tune-every 1 #f))
                    "#:tune-every must be #f or a positive integer (generations between tunes)" tune-every)
  (require-argument "evolve" (exact-in? tune-evaluations 3 #f)
                    "#:tune-evaluations must be an integer >= 3 (evaluations per tune)" tune-evaluations)
  (let ((settings (settings-with-edits `((pop . ,pop) (generations . ,generations) (seed . ,seed)
                    ;; each option as the table says a run records it (breed-option-recorded)
                    ,@(recorded-breed-options options)
                    ,@(if (eq? limit 'dynamic) `((dynamic-min . ,dynamic-min)) '())
                    ;; recorded only when given, so the settings of other runs read as before
                    ,@(if tune-every `((tune-every . ,tune-every) (tune-evaluations . ,tune-evaluations)) '()))
                                       edits)))
    (check-edited-settings "evolve" settings)
    (check-out-directory "evolve" out)    ; last: it creates the directory
    (let* ((start (get-internal-real-time))
           (result (with-checkpoint-directory checkpoint "evolve"
                     (lambda ()
                       (when checkpoint (claim-checkpoint-directory checkpoint "evolve" overwrite))
                       (with-interrupts
                        (lambda ()
                          (run-loop (make-loop task checkpoint keep threads on-generation progress
                                               (view-hook view task) (make-lineage-table) #f out)
                                    (make-position 0 (initial-population task settings seeds) (option 'max-size) '()
                                                   settings #f #f)
                                    (min pop (length seeds)))))))))
      (when out
        (write-result result out #:seconds (seconds-since start) #:threads (thread-count threads))
        (when progress (print-written out)))
      result))))

(define (with-checkpoint-directory dir subr thunk)
  "Call THUNK holding the lock of checkpoint directory DIR, or plainly when DIR is #f."
  (if dir (call-with-checkpoint-lock dir subr thunk) (thunk)))

(define (check-task-name subr task)
  "Raise a usage error of SUBR unless TASK's name can be written to and read back from a .gp
file and a checkpoint (a plain symbol: no spaces, parentheses, ';' or quotes)."
  (let ((name (task-name task)))
    (when name
      (require-argument subr (and (symbol? name) (plain-symbol? name))
                        "the task's name must be a plain symbol (no spaces, parentheses, ';', quotes or '#')" name))))

(define (plain-symbol? sym)
  "True if SYM is written by `write' as its own name and that name is a .gp symbol."
  (let ((text (symbol->string sym)))
    (and (not (string-null? text))
         (string=? text (call-with-output-string (lambda (port) (write sym port))))
         (not (string-any (lambda (c) (memv c '(#\; #\( #\) #\" #\' #\` #\, #\#))) text)))))

(define (exact-in? x lo hi)
  "True for an exact integer in [LO, HI] (HI #f: no upper bound)."
  (and (exact-integer? x) (>= x lo) (or (not hi) (<= x hi))))

(define (check-evolve-arguments pop generations seed dynamic-min)
  "Raise a usage error of evolve, naming the keyword, the value and what is accepted, for the
first of evolve's own settings out of range (the breeding options are the table's:
check-breeding-options)."
  (define (need ok? what value) (require-argument "evolve" ok? what value))
  (need (exact-in? pop 1 #f) "#:pop must be a positive integer" pop)
  (need (exact-in? generations 1 #f) "#:generations must be a positive integer" generations)
  (need (exact-in? seed 0 (- (expt 2 64) 1)) "#:seed must be an integer in [0, 2^64)" seed)
  (need (exact-in? dynamic-min 1 #f) "#:dynamic-min must be a positive integer" dynamic-min))

(define (check-option-relations task pop options)
  "Raise a usage error of evolve for the first breeding option of OPTIONS (already checked by
the table's validation) out of range for the population #:pop POP or TASK: #:elitism at most
#:pop (at most the island population with #:islands > 1), #:islands dividing #:pop, #:migrants
at most the island population, #:crossover-dofs at most the task's DOFs."
  (define (need ok? what value) (require-argument "evolve" ok? what value))
  (let* ((option (lambda (key) (assq-ref options key)))
         (elitism (option 'elitism))
         (islands (option 'islands))
         (dofs (length (task-dofs task)))
         (crossover-dofs (option 'crossover-dofs)))
    (need (<= elitism pop) (format #f "#:elitism must be an integer in [0, #:pop ~a]" pop) elitism)
    (need (zero? (modulo pop islands))
          (format #f "#:islands must divide #:pop ~a (the islands are equal: pop / islands individuals each)" pop)
          islands)
    (let ((size (quotient pop islands)))
      (when (> islands 1)
        (need (<= (option 'migrants) size)
              (format #f "#:migrants must be an integer in [0, ~a] (the island population, #:pop ~a / #:islands ~a)"
                      size pop islands)
              (option 'migrants))
        (need (<= elitism size)
              (format #f "#:elitism must be at most the island population ~a (#:pop ~a / #:islands ~a)" size pop islands)
              elitism)))
    (need (or (eq? crossover-dofs 'all) (<= crossover-dofs dofs))
          (format #f "#:crossover-dofs must be 'all or an integer in [1, ~a] (the task's DOFs)" dofs)
          crossover-dofs)))

(define (check-run-arguments subr threads on-generation out progress keep view)
  "Raise a usage error of SUBR for the first of the run keywords evolve and resume share that
is out of range."
  (define (need ok? what value) (require-argument subr ok? what value))
  (need (exact-in? threads 0 1024) "#:threads must be an integer in [0, 1024] (0: one per core)" threads)
  (need (or (not on-generation) (procedure? on-generation)) "#:on-generation must be #f or a procedure"
        on-generation)
  (need (or (not out) (and (string? out) (not (string-null? out)))) "#:out must be #f or a directory name"
        out)
  (need (boolean? progress) "#:progress must be #t or #f" progress)
  (need (exact-in? keep 1 #f) "#:keep must be an integer >= 1 (the newest checkpoints kept)" keep)
  (need (boolean? view) "#:view must be #t or #f" view))

(define (check-out-directory subr out)
  "Raise a usage error of SUBR unless the #:out directory OUT (when given) can be written: it is
created if missing and a file is written into it (atomically) and deleted, before the run, so
that a run is never lost at its end for want of a place to put its result."
  (when out
    (when (and (file-exists? out) (not (file-is-directory? out)))
      (raise-usage-error subr "#:out ~s exists and is not a directory" out))
    (catch #t
      (lambda ()
        (ensure-directory out)
        (let ((probe (format #f "~a/.evomotion-write-check.~a" out (getpid))))
          (%write-file-atomic probe "")
          (delete-file probe)))
      (lambda (key . args)
        (raise-usage-error subr "#:out ~s cannot be written (~a); checked before the run so that its result is not lost at the end"
                           out (condition-text (cons key args)))))))

;; The deepest genome a .gp file holds (interp's kMaxGenomeDepth).
(define %max-genome-depth 998)

;;; resume

(define*/checked (resume dir #:key (task #f) (threads 0) (on-generation #f) (out 'recorded) (progress #t) (keep 3)
                 (generations #f) (view #f) (edits #f) #:allow-other-keys #:rest keywords)
  "Continue the run checkpointed in DIR and return its result, exactly as the uninterrupted run
would have ended. The task is the one registered under the name the checkpoint records
(walk-task, balance-task, or any registered with register-task!), with the checkpoint's task
settings applied; #:task gives it explicitly instead. If the newest checkpoint cannot be read
or is inconsistent, resume says why and uses the previous one. #:generations (a positive
integer) extends (or shortens) the run. #:view #t as in evolve. #:out DIR writes the result
files there as evolve's #:out does; #:out 'recorded, the default, writes them to the run's own
#:out, which the checkpoint records (nowhere for a checkpoint that records none), and #:out #f
writes none.
#:threads, #:on-generation, #:progress and #:keep are as in evolve. The run locks DIR while it
runs. #:edits, a list of run edits whose start is the checkpoint's own (the edits of a later
checkpoint of the same run, say), replaces them: replay-run resumes the oldest checkpoint with
the newest one's edits."
  (check-keywords "resume" resume keywords)
  (when edits (check-edits "resume" edits))
  (check-checkpoint-directory dir "resume" "the checkpoint directory")
  (require-argument "resume" (or (not task) (task? task)) "#:task must be #f or a task" task)
  (check-run-arguments "resume" threads on-generation (and (not (eq? out 'recorded)) out) progress keep view)
  (require-argument "resume" (or (not generations) (exact-in? generations 1 #f))
                    "#:generations must be #f (the checkpoint's) or a positive integer" generations)
  (unless (file-exists? dir)
    (raise-usage-error "resume" "the checkpoint directory ~s does not exist" dir))
  (when (null? (checkpoint-files dir))
    (raise-usage-error "resume" "~s holds no checkpoint files (checkpoint-NNNNNN.scm): nothing to resume" dir))
  (unless (eq? out 'recorded) (check-out-directory "resume" out))    ; last: it creates the directory
  (call-with-checkpoint-lock dir "resume"
    (lambda () (resume-locked dir task threads on-generation out progress keep generations view edits))))

(define (resume-locked dir task threads on-generation out progress keep generations view edits)
  "resume, once its arguments are checked and DIR is locked."
  (let loop ((files (checkpoint-files dir)) (reasons '()))
    (when (null? files)
      (throw 'evomotion-error "resume" "~A"
             (list (format #f "no readable checkpoint in ~a:~{~%  ~a~}" dir (reverse reasons))) #f))
    (let* ((file (car files))
           (peek (catch #t (lambda () (read-checkpoint-header file)) (lambda args #f)))
           ;; A task that is not registered is not a fault of the file: say so, at once.
           (t (and peek (resolve-task task peek)))
           (header (and t
                        (catch #t
                          (lambda ()
                            (cons t (read-checkpoint file
                                                     (lambda (text) (%string->controller text (task-operators t) file))
                                                     #:dofs (task-dofs t))))
                          (lambda (key . args)
                            (let ((why (condition-text (cons key args))))
                              (format #t "resume: cannot use ~a: ~a~%" file why)
                              (set! reasons (cons why reasons)))
                            #f)))))
      (when (not peek)
        (format #t "resume: cannot use ~a: its header is unreadable~%" file)
        (set! reasons (cons (format #f "~a: its header is unreadable" file) reasons)))
      (if (not header)
          (begin
            (unless (null? (cdr files)) (format #t "resume: using the previous checkpoint ~a~%" (cadr files)))
            (loop (cdr files) reasons))
          (let* ((t (car header))
                 (cp (cdr header))
                 ;; the run's own #:out, recorded in the checkpoint, unless #:out was given
                 (out (if (eq? out 'recorded)
                          (let ((o (out-of-checkpoint peek dir)))
                            (when o (check-out-directory "resume" o))
                            o)
                          out))
                 (settings (let ((s (checkpoint-ref cp 'settings)))
                             (if generations
                                 (cons (cons 'generations generations) (alist-delete 'generations s))
                                 s)))
                 (settings (if edits (resume-edits file settings edits) settings))
                 (g (checkpoint-ref cp 'generation))
                 (pop (checkpoint-ref cp 'population))
                 (fitness (checkpoint-ref cp 'fitness))
                 (history (checkpoint-ref cp 'history))
                 (start (get-internal-real-time))
                 (lineage (data->lineage-table (or (checkpoint-ref cp 'lineage) '())))
                 (champion (datum->champion (checkpoint-ref cp 'champion) t file))
                 (result
                  (with-interrupts
                   (lambda ()
                     (if (>= (+ g 1) (assq-ref settings 'generations))
                         (rescore-final t settings g pop fitness history lineage champion)
                         (let ((options (generation-breed-options (settings-at settings (+ g 1)) pop (last history))))
                           (call-with-values (lambda () (%breed (assq-ref settings 'seed) g pop fitness options))
                             (lambda (next counts origins)
                               ;; An interrupted tune leaves the population as bred: the run's
                               ;; first evaluation then stops at once (a fresh evaluator caches nothing).
                               (let ((tuned (or (tune-into t settings g pop (last history) next origins threads progress)
                                                (cons next origins))))
                                 (run-loop (make-loop t dir keep threads on-generation progress
                                                      (view-hook view t) lineage champion out)
                                           (make-position (+ g 1) (car tuned) (assq-ref options 'max-size) history
                                                          settings (cdr tuned) #f)))))))))))
            (when out
              (write-result result out #:seconds (seconds-since start) #:threads (thread-count threads))
              (when progress (print-written out)))
            result)))))

(define (resume-edits file settings edits)
  "SETTINGS with EDITS for its recorded edits, which must begin with those SETTINGS (read from
checkpoint FILE) records."
  (check-edits "resume" edits)
  (let ((own (settings-edits settings)))
    (unless (and (<= (length own) (length edits)) (equal? own (list-head edits (length own))))
      (raise-usage-error "resume" "#:edits must begin with the edits checkpoint ~a records: ~s" file own))
    (let ((s (settings-with-edits (alist-delete 'edits settings) edits)))
      (check-edited-settings "resume" s)
      s)))

(define (read-checkpoint-header file)
  "The task name and task settings of checkpoint FILE (read from its first forms)."
  (unless (eq? (stat:type (stat file)) 'regular) (error "not a regular file:" file))
  (call-with-input-file file
    (lambda (port)
      (let loop ((acc '()))
        (let ((form (read port)))
          (if (or (eof-object? form) (and (pair? form) (eq? (car form) 'controller)))
              acc
              (loop (if (pair? form) (cons (cons (car form) (and (pair? (cdr form)) (cadr form))) acc) acc))))))))

(define (resolve-task given header)
  "The task to resume with: GIVEN, or the one registered under the checkpoint's task name, with
the checkpoint's task settings applied (stored-task-settings: a checkpoint that does not
record its friction model ran on force-limit)."
  (let* ((name (assq-ref header 'task))
         (base (or given (and (symbol? name) (find-task name))
                   (raise-usage-error "resume"
                                      "the checkpoint's task ~s is not registered (registered: ~a); (register-task! TASK '~a) with the task the run used, or pass #:task"
                                      name (string-join (map symbol->string (sort (registered-tasks) (lambda (a b) (string<? (symbol->string a) (symbol->string b))))) " ")
                                      name))))
    (if (task-def base)
        ;; a checkpoint that carries its figure (creature-form "TEXT") runs on it, and one that
        ;; records its operators (operators NAME ...) on those (a config run's, a task-with
        ;; #:operators variant's)
        (let* ((t (task-with-figure base (let ((text (assq-ref header 'creature-form))) (and (string? text) text))))
               (ops (assq-ref header 'operators))
               (t (if (and (list? ops) (pair? ops) (every symbol? ops)
                           (not (equal? ops (operator-set-names (task-operators t)))))
                      (task-with t #:operators ops)
                      t)))
          (task-with t #:settings (stored-task-settings (or (assq-ref header 'task-settings) '()))))
        base)))

(define (rescore-final task settings g pop fitness history lineage champion)
  "The result of a run that had already finished at checkpoint generation G (CHAMPION: its hall
of fame)."
  (let* ((entry (last history))
         (best (vector-ref pop (assq-ref entry 'best-index)))
         (run (if (task-def task) (simulate best task) ((task-evaluate task) best))))
    (finish (make-loop task #f 3 0 #f #f #f lineage champion) settings (make-scored g pop fitness run entry) history #t #f)))

;;; Timing

(define (seconds-since start)
  "Wall-clock seconds since START (a get-internal-real-time value)."
  (exact->inexact (/ (- (get-internal-real-time) start) internal-time-units-per-second)))

(define (thread-count threads)
  "The simulation threads #:threads THREADS gives (0: one per core)."
  (if (and (integer? threads) (> threads 0)) threads ((@ (ice-9 threads) current-processor-count))))
