;;; (evomotion task-record): the task value (evomotion tasks) builds: the <task> record and
;;; its accessors, the task settings' table as Scheme sees it (sim/spec.cpp's rows), the
;;; constraint settings, a task's operator set, and the registry of tasks by name
;;; (register-task!, which resume and replay look tasks up in). (evomotion tasks) re-exports
;;; the public names; the task constructors and the built-in tasks are there.
(define-module (evomotion task-record)
  #:use-module (evomotion primitives)
  #:use-module (evomotion errors)
  #:use-module (evomotion operators)
  #:use-module (evomotion controllers)
  #:use-module (srfi srfi-1)
  #:use-module (srfi srfi-9)
  #:use-module (srfi srfi-9 gnu)
  #:export (task?
            task-name
            task-kind
            task-def
            task-creature
            task-creature-name
            task-dofs
            task-operators
            task-fitness
            task-style-points
            task-phase
            task-evaluate
            task-summary
            task-settings
            task-setting-names
            task-setting-doc
            task-scene
            task-max-steps
            default-operator-names
            thesis-operator-names
            appendix-e-operator-names
            register-task!
            find-task
            registered-tasks
            %make-task
            setting-keywords
            keyword-settings
            trace-names
            constraint-settings
            operator-set-withheld
            task-operator-set
            builtin-task-names
            unset))

;;; Tasks

(define-record-type <task>
  (%make-task name kind def creature-name dofs operators fitness style-points phase evaluate summary)
  %task?
  (name %task-name)                  ; a symbol, or #f
  (kind %task-kind)                  ; 'simulation or 'expression
  (def %task-def)                    ; a <task-def>, or #f for an expression task
  (creature-name %task-creature-name); a symbol
  (dofs %task-dofs)                  ; symbols
  (operators %task-operators)        ; an <operator-set> over the creature's inputs
  (fitness %task-fitness)            ; (lambda (run phase) ...)
  (style-points %task-style-points)  ; ((NAME . (lambda (run) ...)) ...)
  (phase %task-phase)                ; (lambda (generation generations) ...)
  (evaluate %task-evaluate)          ; expression tasks: (lambda (controller) record)
  (summary %task-summary))           ; #f, or (lambda (run) TEXT): what the progress line shows of the best

;; The public accessors are procedures with docstrings (,describe) that name themselves in a
;; usage error; define-record-type's are macros without either.
(define (task? obj)
  "True if OBJ is a task (walk-task, make-task, task-with, ...)."
  (%task? obj))

(define-checked-accessors task? "a task"
  (task-name %task-name "(task-name TASK): its name, a symbol (walk-task), or #f.")
  (task-kind %task-kind "(task-kind TASK): 'simulation or 'expression.")
  (task-def %task-def "(task-def TASK): the simulation's definition (world, scene, episode, creature), or #f for an expression task.")
  (task-creature-name %task-creature-name "(task-creature-name TASK): the name of its creature, a symbol.")
  (task-dofs %task-dofs "(task-dofs TASK): its creature's DOF names, the genomes a controller has, in order.")
  (task-operators %task-operators "(task-operators TASK): its operator set (primitives and input names).")
  (task-fitness %task-fitness
   "(task-fitness TASK): its fitness procedure, (lambda (RUN PHASE) ...); (evaluate C TASK) scores a controller with it and the style points.")
  (task-style-points %task-style-points
   "(task-style-points TASK): its style points, ((NAME . (lambda (RUN) PENALTY)) ...), weighted by the phase.")
  (task-phase %task-phase "(task-phase TASK): its phase procedure, (lambda (GENERATION GENERATIONS) ...), gritz-phase by default.")
  (task-evaluate %task-evaluate "(task-evaluate TASK): an expression task's (lambda (CONTROLLER) VALUE); #f for a simulation task.")
  (task-summary %task-summary "(task-summary TASK): #f, or (lambda (RUN) TEXT), what evolve's progress line shows of each generation's best run."))

(set-record-type-printer! <task>
  (lambda (task port)
    (format port "#<task ~a ~a~a>" (or (task-name task) "(unnamed)") (task-creature-name task)
            (if (task-def task) (format #f ", ~a steps" (task-max-steps task)) ""))))

(define (check-task subr task)
  "Raise a usage error of SUBR unless TASK is a task."
  (unless (task? task) (raise-usage-error subr "the argument must be a task, not ~s" task)))

(define (task-creature task)
  "The creature of the simulation task TASK."
  (check-task "task-creature" task)
  (unless (task-def task) (raise-usage-error "task-creature" "an expression task has no creature"))
  (%task-def-creature (task-def task)))

(define (task-settings task)
  "The simulator settings of TASK as an alist, one entry per task setting but creature
(task-setting-names; docs/scheme.md, \"Task settings\"). '() for an expression task."
  (check-task "task-settings" task)
  (if (task-def task) (%task-def-settings (task-def task)) '()))

(define task-setting-table
  ;; ((KEY DOC REPORTED?) ...): the simulator's one table of task settings (sim/spec.cpp).
  (%task-setting-table))

(define (task-setting-names)
  "The keys of every task setting, in the simulator's table order: the keys of a settings
alist (make-task's #:settings, task-settings) and keywords of make-task and task-with."
  (map car task-setting-table))

(define (setting-keywords)
  "The task settings as keywords: what make-task and task-with accept besides their own."
  (map symbol->keyword (task-setting-names)))

(define (task-setting-doc key)
  "What the task setting KEY (a symbol) accepts, a string; #f for an unknown key."
  (let ((row (assq key task-setting-table)))
    (and row (cadr row))))

(define (task-scene task)
  "The scene of the simulation task TASK: ground, beam, or a scene description (see make-scene)."
  (assq-ref (task-settings task) 'scene))

(define (keyword-settings subr proc rest)
  "The task settings among the keyword arguments REST of PROC (a define* procedure declared
with #:allow-other-keys), as (KEY . VALUE) in the order given: a keyword that is not PROC's
own but names a task setting (task-setting-names) is one. Any other keyword is a usage error
of SUBR naming the valid ones."
  (let ((own (procedure-keywords proc))
        (names (task-setting-names)))
    (let loop ((rest rest) (out '()))
      (cond ((null? rest) (reverse out))
            ((not (keyword? (car rest)))
             (raise-usage-error subr "expected #:KEYWORD VALUE arguments after the required ones, found ~s" (car rest)))
            ((null? (cdr rest)) (raise-usage-error subr "keyword ~s has no value" (car rest)))
            ((memq (car rest) own) (loop (cddr rest) out))
            ((memq (keyword->symbol (car rest)) names)
             (let ((key (keyword->symbol (car rest))) (value (cadr rest)))
               (loop (cddr rest) (cons (cons key (if (eq? key 'trace) (trace-names value) value)) out))))
            (else
             (raise-usage-error subr "unknown keyword ~s; the keywords of ~a are ~a, and every task setting: ~a"
                                (car rest) subr
                                (string-join (map (lambda (k) (format #f "~s" k)) own) " ")
                                (string-join (map symbol->string names) " ")))))))

(define (trace-names trace)
  "TRACE's channel names as strings (inputs such as (pos y root) written out)."
  (if (list? trace) (map (lambda (t) (if (pair? t) (input->string t) t)) trace) trace))

(define (task-max-steps task)
  "The episode length of TASK in simulation steps."
  (check-task "task-max-steps" task)
  (assq-ref (task-settings task) 'max-steps))

(define constraint-defaults
  ;; Each constraint's setting when it is named without a threshold (thesis 5.2).
  '((max-height . 2.0) (inactivity . (100 0.02)) (forward . 0.2) (horizontal . 0.3)
    (ground-contact . #t)))

(define extra-constraint-defaults
  ;; evomotion's own constraints: on only when named, never by 'all (the thesis's tasks keep
  ;; exactly the thesis's constraints). fallen: the root below 0.4 of the standing height;
  ;; off-clip: the root farther than 0.5 m from the reference clip's (a track-task's creature).
  '((fallen . 0.4) (off-clip . 0.5)))

(define (constraint-settings constraints)
  "The settings alist for #:constraints: 'all (every constraint of thesis 5.2 at its thesis
threshold), 'none, or a list whose items are a constraint name (max-height inactivity forward
horizontal ground-contact fallen off-clip) or (NAME . THRESHOLD), e.g. '(max-height (forward . 0.5)
(inactivity 50 0.01) (fallen 0.5 contact)); constraints not listed are off. fallen and
off-clip are never part of 'all."
  (define known (append constraint-defaults extra-constraint-defaults))
  (cond ((eq? constraints 'all)
         (append constraint-defaults (map (lambda (c) (cons (car c) #f)) extra-constraint-defaults)))
        ((eq? constraints 'none) (map (lambda (c) (cons (car c) #f)) known))
        ((list? constraints)
         (let ((given (map (lambda (item)
                             (let ((name (if (pair? item) (car item) item)))
                               (unless (assq name known)
                                 (raise-usage-error "make-task" "unknown constraint ~s; known: ~s" name
                                                    (map car known)))
                               (if (pair? item) item (assq name known))))
                           constraints)))
           (map (lambda (c) (or (assq (car c) given) (cons (car c) #f))) known)))
        (else (raise-usage-error "make-task" "#:constraints must be 'all, 'none or a list, not ~s"
                                 constraints))))

(define (operator-set-withheld ops)
  "The input names (strings) of operator set OPS that generation and mutation never draw."
  (let ((drawn (%operator-set-terminals ops)))
    (remove (lambda (in) (member in drawn)) (%operator-set-inputs ops))))

(define (task-operator-set ops inputs subr . withheld)
  "The operator set for a task whose creature offers INPUTS (strings): OPS may be an operator
set (its primitives and constants are kept, its inputs replaced by INPUTS) or a list of
primitive names. WITHHELD, when given, lists the input names (symbols or strings) evolution
never draws; otherwise an operator set OPS keeps withholding those of its own withheld inputs
that INPUTS has."
  (let* ((withheld (if (pair? withheld)
                       (map input->string (car withheld))
                       (if (operator-set? ops) (operator-set-withheld ops) '())))
         (set (cond ((operator-set? ops)
                     (if (equal? (map input->string (operator-set-inputs ops)) inputs)
                         ops
                         (operator-set (operator-set-names ops) #:constants (operator-set-constants ops)
                                       #:inputs inputs)))
                    ((list? ops) (operator-set ops #:inputs inputs))
                    (else (raise-usage-error subr "#:operators must be an operator set or a list of names, not ~s" ops)))))
    (for-each (lambda (w)
                (unless (member w inputs)
                  (raise-usage-error subr "#:withheld names ~a, which is not one of the creature's inputs ~s" w inputs)))
              withheld)
    (let ((terminals (if (null? withheld) '() (remove (lambda (in) (member in withheld)) inputs))))
      (when (and (pair? withheld) (null? terminals))
        (raise-usage-error subr "#:withheld ~s withholds every input of the creature" withheld))
      (if (equal? terminals (if (null? (operator-set-withheld set)) '() (%operator-set-terminals set)))
          set
          (%operator-set-with-terminals set terminals)))))

(define registry (make-hash-table))

(define builtin-task-names
  ;; The tasks this module defines and registers; make-task and register-task! refuse to
  ;; replace them (a checkpoint naming walk-task must find walk-task).
  '(walk-task balance-task thesis-walk-task thesis-balance-task stand-task))

(define unset (list 'unset))  ; a keyword's default meaning "not given"

(define (register-task! task . name)
  "Register TASK under NAME (a symbol; default the task's own name) so that resume finds it
by the name a checkpoint records. Returns TASK. The built-in tasks' names cannot be given to
another task."
  (unless (task? task) (raise-usage-error "register-task!" "the first argument must be a task, not ~s" task))
  (let ((key (if (pair? name) (car name) (task-name task))))
    (unless (symbol? key) (raise-usage-error "register-task!" "a task name must be a symbol, not ~s" key))
    (let ((old (hashq-ref registry key #f)))
      (when (and old (not (eq? old task)) (memq key builtin-task-names))
        (raise-usage-error "register-task!" "~a is a built-in task and cannot be replaced; register this task under another name"
                           key)))
    (hashq-set! registry key task)
    task))

(define (find-task name)
  "The task registered under NAME, or #f."
  (hashq-ref registry name #f))

(define (registered-tasks)
  "The names of every registered task."
  (hash-map->list (lambda (k v) k) registry))

(define default-operator-names
  ;; The primitives of make-task's default operator set: appendix E's eight plus sin
  ;; and cos, which give evolution an oscillator of the time input in one node
  ;; (docs/tuning.md, its first table).
  '(+ - * / abs iflz > < sin cos))

(define thesis-operator-names
  ;; The nodes the thesis ran, 4.0.4.1: "binary operators +,-,*,/ (protected divide), unary
  ;; operator Absolute and a ternary operator IFLZ"; appendix D's configuration lists the same
  ;; six. Appendix E is the complete set coded, which adds > and < (appendix-e-operator-names).
  '(+ - * / abs iflz))

(define appendix-e-operator-names
  ;; Appendix E, "Complete Set of Functions coded into the system": the six of 4.0.4.1 with
  ;; > and <, which the thesis coded but did not run.
  '(+ - * / abs iflz > <))

