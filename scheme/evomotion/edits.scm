;;; (evomotion edits): changes made to a run between generations, as data.
;;;
;;; An edit is a list (GENERATION KEY VALUE): from GENERATION on, KEY has VALUE. A run's edits
;;; are kept, in the order they were made, under the key `edits' of its settings alist, so they
;;; are written into every checkpoint; evolve (#:edits), resume and replay-run apply them at
;;; the same generations, so a run steered live ends exactly as its replay (docs/laboratory.md,
;;; "Live runs"). KEY and VALUE:
;;;   mutation RATE, crossover RATE       breeding rates in [0, 1], for the breeding that
;;;   tournament SIZE                     makes GENERATION (and every later one)
;;;   fitness NAME, style-points NAME     a procedure or style-point alist registered with
;;;                                       register-fitness! (or the symbol task: the task's own),
;;;                                       scoring GENERATION on
;;;   phase P                             a constant phase P in [0, 1] from GENERATION on
;;;                                       (or the symbol task: the task's phase procedure)
;;;   inject TEXT                         a controller's .gp text, put into the last slot not
;;;                                       yet injected of GENERATION's population before it is
;;;                                       evaluated
;;; Nothing here keeps state but the registry of named fitness procedures.
(define-module (evomotion edits)
  #:use-module (evomotion primitives)
  #:use-module (evomotion errors)
  #:use-module (evomotion operators)
  #:use-module (evomotion controllers)
  #:use-module (evomotion fitness)
  #:use-module (evomotion tasks)
  #:use-module (evomotion breeding)
  #:use-module (srfi srfi-1)
  #:export (edit-keys
            register-fitness!
            find-fitness
            check-edit
            check-edited-settings
            settings-edits
            settings-with-edits
            settings-at
            task-at
            inject-at
            edits-at
            current-live-hook))

(define edit-keys '(mutation crossover tournament fitness style-points phase inject))

(define fitness-registry (make-hash-table))

(define (register-fitness! name value)
  "Register VALUE, a fitness procedure (lambda (run phase) ...) or a style-point alist
((NAME . (lambda (run) PENALTY)) ...), under NAME (a symbol), for run edits: (run-edit! R
#:fitness NAME) or #:style-points NAME. A checkpoint records the name, so resume and
replay-run find the same VALUE again when it is registered under the same name. Returns NAME."
  (unless (symbol? name) (raise-usage-error "register-fitness!" "the name must be a symbol, not ~s" name))
  (when (eq? name 'task) (raise-usage-error "register-fitness!" "the name task is reserved (the task's own)"))
  (unless (or (procedure? value)
              (and (list? value) (every (lambda (e) (and (pair? e) (symbol? (car e)) (procedure? (cdr e)))) value)))
    (raise-usage-error "register-fitness!"
                       "the value must be a fitness procedure or a style-point alist ((NAME . PROCEDURE) ...), not ~s" value))
  (hashq-set! fitness-registry name value)
  name)

(define (find-fitness subr name kind)
  "The registered value NAME, checked to be of KIND ('fitness: a procedure, 'style-points: an
alist); raise a usage error in SUBR otherwise."
  (let ((value (hashq-ref fitness-registry name #f)))
    (cond ((not value)
           (raise-usage-error subr "no fitness procedure or style points are registered as ~s (register-fitness! it first)" name))
          ((and (eq? kind 'fitness) (not (procedure? value)))
           (raise-usage-error subr "~s is registered as style points, not a fitness procedure" name))
          ((and (eq? kind 'style-points) (procedure? value))
           (raise-usage-error subr "~s is registered as a fitness procedure, not style points" name))
          (else value))))

(define* (check-edit subr key value #:optional (where ""))
  "Raise a usage error in SUBR unless (KEY VALUE) is a valid edit; WHERE starts the message of
a breeding option's (\"the edit at generation G: \")."
  (define (fail fmt . args) (apply raise-usage-error subr fmt args))
  (case key
    ((mutation crossover tournament)
     ;; breeding options: the table's one validation (interp's validate(BreedOptions))
     (check-breeding-options subr (list (cons key value)) (format #f "~a#:~a ~s: " where key value)))
    ((fitness style-points)
     (unless (symbol? value)
       (fail "#:~a must be the name of a value registered with register-fitness! (or 'task), not ~s" key value))
     (unless (eq? value 'task) (find-fitness subr value key)))
    ((phase)
     (unless (or (eq? value 'task) (and (real? value) (not (nan? value)) (<= 0 value 1)))
       (fail "#:phase must be a real in [0, 1] or 'task, not ~s" value)))
    ((inject)
     (unless (string? value) (fail "an injected controller must be given as its .gp text, not ~s" value)))
    (else (fail "unknown edit ~s; known: ~s" key edit-keys))))

(define (check-edited-settings subr settings)
  "Raise a usage error of SUBR unless the breeding options SETTINGS give, at generation 0 and
at every generation an edit of SETTINGS takes effect, pass the check breeding makes
(check-breeding-options), and that no generation is given more injected controllers than its
population: an edit is refused before it is applied or recorded, not found by %breed when
its generation is bred (a #:tournament of 2000000 once killed the run and every resume of
it)."
  (require-argument "check-edited-settings" (string? subr) "the first argument must be a procedure name (a string)" subr)
  (require-argument "check-edited-settings" (and (list? settings) (every (lambda (e) (and (pair? e) (symbol? (car e)))) settings)
                                                 (list? (settings-edits settings))
                                                 (every (lambda (e) (and (list? e) (= (length e) 3) (exact-integer? (car e))))
                                                        (settings-edits settings)))
                    "the second argument must be a settings alist with (edits (GENERATION KEY VALUE) ...)" settings)
  (for-each (lambda (g)
              (check-breeding-options subr (settings-at settings g)
                                      (if (= g 0) ""
                                          (format #f "the edits taking effect at generation ~a: " g)))
              (let ((k (count (lambda (e) (eq? (car e) 'inject)) (edits-at settings g)))
                    (pop (assq-ref settings 'pop)))
                (when (and (exact-integer? pop) (> k pop))
                  (raise-usage-error subr "~a controllers injected at generation ~a, more than its population of ~a (each takes a slot of its own)"
                                     k g pop))))
            (delete-duplicates (cons 0 (map car (settings-edits settings))))))

(define (settings-edits settings)
  "The edits recorded in SETTINGS, oldest first."
  (or (assq-ref settings 'edits) '()))

(define (settings-with-edits settings edits)
  "SETTINGS with EDITS appended to its recorded edits (SETTINGS itself when EDITS is empty, so
that a run without edits has no edits entry)."
  (require-argument "settings-with-edits" (and (list? settings) (every pair? settings))
                    "the settings must be an alist" settings)
  (require-argument "settings-with-edits" (list? edits) "the edits must be a list of (GENERATION KEY VALUE)" edits)
  (if (null? edits)
      settings
      (append (alist-delete 'edits settings) `((edits . ,(append (settings-edits settings) edits))))))

(define (edits-at settings generation)
  "The (KEY VALUE) edits taking effect at GENERATION, in order."
  (filter-map (lambda (e) (and (= (car e) generation) (cdr e))) (settings-edits settings)))

(define (latest settings generation key default)
  "The value of the last edit of KEY at or before GENERATION, or DEFAULT."
  (fold (lambda (e acc) (if (and (<= (car e) generation) (eq? (cadr e) key)) (caddr e) acc))
        default (settings-edits settings)))

(define (settings-at settings generation)
  "SETTINGS with the breeding keys (mutation, crossover, tournament) as the edits up to
GENERATION set them: the settings breeding GENERATION uses."
  (fold (lambda (key s)
          (let ((v (latest settings generation key #f)))
            (if v (cons (cons key v) (alist-delete key s)) s)))
        settings '(mutation crossover tournament)))

(define (task-at task settings generation)
  "TASK with the fitness, style points and phase the edits up to GENERATION set: the task
that scores GENERATION. TASK itself when no such edit applies."
  (let ((fitness (latest settings generation 'fitness 'task))
        (style (latest settings generation 'style-points 'task))
        (phase (latest settings generation 'phase 'task)))
    (if (and (eq? fitness 'task) (eq? style 'task) (eq? phase 'task))
        task
        (task-with task
                   #:fitness (if (eq? fitness 'task) (task-fitness task) (find-fitness "evolve" fitness 'fitness))
                   #:style-points (if (eq? style 'task) (task-style-points task)
                                      (find-fitness "evolve" style 'style-points))
                   #:phase (if (eq? phase 'task) (task-phase task) (constant-phase (exact->inexact phase)))))))

(define (inject-at task settings generation population)
  "POPULATION (a vector) with the controllers injected at GENERATION in its last slots: the
first injected controller in the last slot, the next one before it, and so on (at most the
population's size). POPULATION itself when none is."
  (let ((texts (filter-map (lambda (e) (and (eq? (car e) 'inject) (cadr e))) (edits-at settings generation))))
    (if (null? texts)
        population
        (let ((pop (vector-copy population)) (n (vector-length population)))
          (for-each (lambda (text k)
                      (when (< k n)
                        (vector-set! pop (- n 1 k) (%string->controller text (task-operators task) "injected"))))
                    texts (iota (length texts)))
          pop))))

(define current-live-hook
  ;; A procedure the evolve loop of a live run (start-evolve) calls at its boundaries, or #f:
  ;; (HOOK 'start TASK SETTINGS GENERATION) once the run has begun (GENERATION: the first it
  ;; evaluates); (HOOK 'generation G POPULATION FITNESS ENTRY)
  ;; after generation G is scored, before its checkpoint: returns the edits ((KEY VALUE) ...)
  ;; made since, which take effect at generation G + 1, or 'stop to end the run.
  (make-parameter #f))
