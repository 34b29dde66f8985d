;;; (evomotion run-state): a run of the evolution loop as one record, and the observers that
;;; watch it, as ECJ's Statistics chain watches its EvolutionState.
;;;
;;; A <run-state> holds what one call of the loop keeps fixed (the task, the run's checkpoint
;;; directory and #:out, the lineage table, the evaluator) and where it is (the generation just
;;; scored: its population, fitness, run records and history entry, the settings with the live
;;; edits made so far), and whether an observer asked it to stop. The loop (evomotion
;;; generations) announces each phase of a generation to the run's observers, in the order of
;;; the list, and each observer answers the phases it names:
;;;
;;;   start              the loop begins (before generation FIRST is evaluated)
;;;   after-evaluation   a generation is scored and its history entry made: reporting
;;;                      (the progress line, the #:view window)
;;;   before-checkpoint  steering: an observer may stop the run (run-state-stop!) or edit its
;;;                      settings (set-run-state-settings!); the checkpoint records the edits
;;;   checkpoint         the checkpoint is written (the background writer)
;;;   end                the run ends (finish): the last checkpoint is complete
;;;   unwind             the loop is left, by its end or by an error
;;;
;;; The observers evolve and resume install are (evomotion observers)'s.
(define-module (evomotion run-state)
  #:use-module (evomotion primitives)
  #:use-module (evomotion controllers)
  #:use-module (evomotion tasks)
  #:use-module (evomotion statistics)
  #:use-module (evomotion provenance)
  #:use-module (srfi srfi-1)
  #:use-module (srfi srfi-9)
  #:export (make-run-state
            run-state?
            run-state-task
            run-state-checkpoint-dir
            run-state-keep
            run-state-threads
            run-state-progress?
            run-state-lineage
            run-state-out
            run-state-observers
            run-state-champion
            set-run-state-champion!
            run-state-evaluator
            set-run-state-evaluator!
            run-state-port
            run-state-bar
            run-state-begun
            run-state-first
            run-state-generation
            run-state-population
            run-state-fitness
            run-state-records
            run-state-entry
            run-state-history
            run-state-settings
            set-run-state-settings!
            run-state-clock
            run-state-scored!
            run-state-started!
            run-state-stop!
            run-state-stop?
            run-state-steady
            set-run-state-steady!
            run-state-generations
            update-champion!
            champion->datum
            datum->champion
            make-observer
            observer?
            observer-name
            observe!
            observer-phases))

(define observer-phases
  ;; The phases of a run, in the order the loop announces them (above).
  '(start after-evaluation before-checkpoint checkpoint end unwind))

(define-record-type <run-state>
  (%make-run-state task checkpoint-dir keep threads progress? lineage out observers champion
                   evaluator port bar begun first
                   generation population fitness records entry history settings clock stop? steady)
  run-state?
  ;; fixed for one call of the loop
  (task run-state-task)                         ; the task evolved
  (checkpoint-dir run-state-checkpoint-dir)     ; #:checkpoint DIR, or #f
  (keep run-state-keep)                         ; the newest checkpoints kept
  (threads run-state-threads)                   ; #:threads
  (progress? run-state-progress?)               ; #t: progress lines (and tune's lines)
  (lineage run-state-lineage)                   ; the run's lineage table
  (out run-state-out)                           ; #:out DIR, or #f: recorded in each checkpoint
  (observers run-state-observers)               ; the observers, in the order they are called
  ;; the hall of fame: #f or (KEY GENERATION CONTROLLER)
  (champion run-state-champion set-run-state-champion!)
  ;; set when the loop starts (run-state-started!)
  (evaluator run-state-evaluator set-run-state-evaluator!) ; simulation tasks: the <evaluator>
  (port run-state-port set-run-state-port!)     ; where progress goes
  (bar run-state-bar set-run-state-bar!)        ; the in-generation progress bar, or #f
  (begun run-state-begun set-run-state-begun!)  ; get-internal-real-time at the start
  (first run-state-first set-run-state-first!)  ; the first generation this call evaluates
  ;; the generation just scored (run-state-scored!)
  (generation run-state-generation set-run-state-generation!)
  (population run-state-population set-run-state-population!) ; a vector of controllers
  (fitness run-state-fitness set-run-state-fitness!)          ; their fitness (-inf.0: invalid)
  (records run-state-records set-run-state-records!)          ; their run records (or values)
  (entry run-state-entry set-run-state-entry!)                ; its history entry
  (history run-state-history set-run-state-history!)          ; the entries so far, oldest first
  (settings run-state-settings set-run-state-settings!)       ; the run's settings, edits so far
  (clock run-state-clock set-run-state-clock!)                ; when its evaluation began
  (stop? run-state-stop? set-run-state-stop?!)                ; an observer asked to stop
  ;; a steady-state run: its checkpoints' (steady ...) datum (evomotion steady-state), or #f
  (steady run-state-steady set-run-state-steady!))

(define* (make-run-state task #:key (checkpoint-dir #f) (keep 3) (threads 0) (progress? #f)
                         lineage (observers '()) (champion #f) (out #f))
  "The state of a run of TASK not started yet."
  (%make-run-state task checkpoint-dir keep threads progress? lineage out observers champion
                   #f #f #f #f #f  #f #f #f #f #f '() #f #f #f #f))

(define (run-state-started! run evaluator port bar begun first settings)
  "Record in RUN how its loop starts: the EVALUATOR, the progress PORT and BAR, the time BEGUN,
the FIRST generation it evaluates and the SETTINGS it starts with."
  (set-run-state-evaluator! run evaluator)
  (set-run-state-port! run port)
  (set-run-state-bar! run bar)
  (set-run-state-begun! run begun)
  (set-run-state-first! run first)
  (set-run-state-settings! run settings))

(define (run-state-scored! run g population fitness records entry history settings clock)
  "Record in RUN that generation G is scored."
  (set-run-state-generation! run g)
  (set-run-state-population! run population)
  (set-run-state-fitness! run fitness)
  (set-run-state-records! run records)
  (set-run-state-entry! run entry)
  (set-run-state-history! run history)
  (set-run-state-settings! run settings)
  (set-run-state-clock! run clock)
  (set-run-state-stop?! run #f))

(define (run-state-stop! run)
  "Ask RUN to stop after this generation (its checkpoint is still written)."
  (set-run-state-stop?! run #t))

(define (run-state-generations run)
  "The generations RUN's settings ask for."
  (assq-ref (run-state-settings run) 'generations))

;;; The hall of fame (result-best-ever): the best of the generations' bests, compared at full
;;; style points (phase 1), since an earlier generation's fitness, scored at a lower phase, is
;;; not comparable with a later one's; a key only the generation's best has (its terms are kept).

(define (champion-key entry)
  "The fitness the best of history ENTRY would have at phase 1, or #f for an invalid one."
  (let ((f (assq-ref entry 'best)) (p (assq-ref entry 'phase)) (terms (or (assq-ref entry 'terms) '())))
    (and (valid-fitness? f) (real? p) (every (lambda (t) (real? (cdr t))) terms)
         (exact->inexact (+ f (* (- 1 p) (apply + (map cdr terms))))))))

(define (update-champion! run g entry pop fitness task settings lineage)
  "Make the best of generation G (history ENTRY) RUN's champion if its phase-1 fitness beats it."
  (let ((key (champion-key entry)) (champ (run-state-champion run)))
    (when (and key (or (not champ) (> key (car champ))))
      (set-run-state-champion! run (list key g (best-controller pop fitness entry task settings lineage))))))

(define (champion->datum champ)
  "The checkpoint form's value of a champion: (KEY GENERATION CONTROLLER-TEXT)."
  (and champ (list (car champ) (cadr champ) (controller->string (caddr champ)))))

(define (datum->champion datum task file)
  "The champion of a checkpoint's (champion ...) form, or #f (none, or a checkpoint without one)."
  (and (list? datum) (= (length datum) 3) (real? (car datum)) (string? (caddr datum))
       (list (car datum) (cadr datum) (%string->controller (caddr datum) (task-operators task) file))))

;;; Observers

(define-record-type <observer>
  (%make-observer name procedures)
  observer?
  (name observer-name)                  ; a symbol, for the reader
  (procedures observer-procedures))     ; ((PHASE . (lambda (RUN) ...)) ...)

(define (make-observer name . phases)
  "An observer called NAME answering the PHASES, given as PHASE PROCEDURE ...: each
PROCEDURE is called with the run state when the loop announces its PHASE."
  (let loop ((rest phases) (acc '()))
    (cond ((null? rest) (%make-observer name (reverse acc)))
          ((not (memq (car rest) observer-phases))
           (error "make-observer: unknown phase" (car rest)))
          (else (loop (cddr rest) (cons (cons (car rest) (cadr rest)) acc))))))

(define (observe! run phase)
  "Announce PHASE to RUN's observers, in order."
  (for-each (lambda (o)
              (let ((proc (assq-ref (observer-procedures o) phase)))
                (when proc (proc run))))
            (run-state-observers run)))
