;;; (evomotion evolve): evolve and resume, the evolution loop's two entry points. Its parts are
;;; modules of their own, whose public names this module re-exports: the run state and its
;;; observers (evomotion run-state, evomotion observers), the loop (evomotion generations),
;;; the arguments' checks (evomotion run-arguments), resume (evomotion resume), the result
;;; record and its files (evomotion result), the statistics of a generation (evomotion
;;; statistics), scoring and fitness errors (evomotion scoring), the progress display and the
;;; #:view hook (evomotion progress), the metadata of the best and replay (evomotion
;;; provenance). One generation: (evomotion generations).
;;;
;;; Ctrl-C (SIGINT) during evolve sets a flag, checked between chunks of evaluations and
;;; between generations: the run stops cleanly at that boundary, keeping the last checkpoint.
;;; In the REPL evolve then returns the result so far (result-interrupted? is #t); outside it
;;; (a script, -c, piped input) the program exits with status 130. A second Ctrl-C restores the
;;; previous SIGINT behaviour. interrupt-evolution stops a run the same way but always returns.
(define-module (evomotion evolve)
  #:use-module (evomotion primitives)
  #:use-module (evomotion errors)
  #:use-module (evomotion controllers)
  #:use-module (evomotion tasks)
  #:use-module (evomotion breeding)
  #:use-module (evomotion checkpoints)
  #:use-module (evomotion edits)
  #:use-module (evomotion lineage)
  #:use-module (evomotion result)
  #:use-module (evomotion statistics)
  #:use-module (evomotion scoring)
  #:use-module (evomotion provenance)
  #:use-module (evomotion observers)
  #:use-module (evomotion generations)
  #:use-module (evomotion run-arguments)
  #:use-module (evomotion resume)
  #:use-module (evomotion steady-state)
  #:export (evolve
            interrupt-evolution)
  #:re-export (resume
               controller-intron-share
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

(define (interrupt-evolution)
  "Ask the running evolve (or resume) to stop at its next evaluation boundary, as Ctrl-C does:
it returns its result so far, with result-interrupted? true, and keeps its last checkpoint
(unlike Ctrl-C in a script, it never exits the program). Callable from an #:on-generation
hook or another thread."
  (%raise-interrupt))

(define*/checked-also (evolve task #:key (pop 500) (generations 50) (seed 1) (threads 0)
                 ;; Besides these, every breeding option of the one table (interp/breed_spec.cpp:
                 ;; breed-option-names, defaults from C++'s BreedOptions) is a keyword.
                 (dynamic-min 20) (breeding '())
                 (seeds '()) (checkpoint #f) (keep 3) (on-generation #f) (out #f) (progress #t)
                 (view #f) (overwrite #f) (edits '()) (tune-every #f) (tune-evaluations 200)
                 (arrivals #f)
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
#:steady-state #t runs the asynchronous steady state instead of generations: after generation
0, #:in-flight K children (0, the default: the evaluator's slots) are kept in evaluation, and
each one that returns replaces the population's worst unless it is worse, and one more child is
bred and sent; every #:pop arrivals count as a generation (stats, checkpoints); #:arrival 'any
(the default) takes children as they return, recording the order in the checkpoints and in
#:out's arrivals.scm, 'in-order in the order they were bred (the same on any machine); #:arrivals
LOG (a list of child ids or an arrivals.scm file) replays a run's order (docs/evolution.md,
\"Asynchronous steady state\");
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
  (check-steady-state options tune-every edits arrivals)
  (when arrivals (read-arrival-log "evolve" arrivals))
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
                          (parameterize ((current-arrival-log (and arrivals (read-arrival-log "evolve" arrivals))))
                           (run-loop (make-run task #:checkpoint-dir checkpoint #:keep keep #:threads threads
                                              #:on-generation on-generation #:progress? progress #:view? view
                                              #:lineage (make-lineage-table) #:out out)
                                    0 (initial-population task settings seeds) (option 'max-size) '() settings #f
                                    (min pop (length seeds))))))))))
      (when out
        (write-result result out #:seconds (seconds-since start) #:threads (thread-count threads))
        (when progress (print-written out)))
      result))))
