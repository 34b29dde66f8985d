;;; (evomotion provenance): the metadata a best controller carries (fitness, generation,
;;; phase, seed, task name and changed task settings, lineage), attached to the controller
;;; directly, and what reads it back: controller-task and replay. (evomotion evolve)
;;; re-exports the public names.
(define-module (evomotion provenance)
  #:use-module (evomotion errors)
  #:use-module (evomotion operators)
  #:use-module (evomotion controllers)
  #:use-module (evomotion metadata)
  #:use-module (evomotion fitness)
  #:use-module (evomotion tasks)
  #:use-module (evomotion task-run)
  #:use-module (evomotion creatures)
  #:use-module (evomotion primitives)
  #:use-module (evomotion lineage)
  #:use-module (evomotion statistics)
  #:use-module (srfi srfi-1)
  #:use-module (srfi srfi-11)
  #:export (best-controller
            task-meta
            controller-task
            replay
            stored-task-settings
            settings-meta
            figure-text
            task-with-figure
            controller-figure-text))

(define* (best-controller population fitness entry task settings #:optional (lineage #f))
  "The best controller of a generation (history ENTRY names it), with its provenance metadata
(best-meta), and its index and main line when LINEAGE, the run's lineage table, is given."
  (let ((c (vector-ref population (assq-ref entry 'best-index))))
    (controller-with-meta "evolve" c
                          (best-meta entry task settings
                                     (append (if lineage
                                                 (lineage-meta lineage (assq-ref entry 'generation) (assq-ref entry 'best-index))
                                                 '())
                                             ;; read-controller compares it: a file edited since
                                             ;; is said to have a stale fitness
                                             `((genomes-hash . ,(controller-hash c))))))))

(define (legacy-setting datum)
  "A task setting as files written before the spec's datum form (no (meta-format 2) entry)
wrote it: true and false for #t and #f, (vector X ...) for a vector, (list X ...) for a list,
(trace DATUM ...) for a list of trace channel names. Read only: files now hold the value the
spec prints (the datum of sim/spec.cpp's row, which Guile reads as it is)."
  (cond ((eq? datum 'true) #t)
        ((eq? datum 'false) #f)
        ((and (pair? datum) (eq? (car datum) 'vector)) (list->vector (cdr datum)))
        ((and (pair? datum) (eq? (car datum) 'trace)) (map input->string (cdr datum)))
        ((and (pair? datum) (eq? (car datum) 'list)) (cdr datum))
        (else datum)))

(define meta-format
  ;; The format of the metadata evolve writes: 2, task settings as the spec prints them
  ;; (recorded as (meta-format 2)); a file without the entry is of format 1 (legacy-setting).
  2)

(define recorded-always
  ;; Settings written to a best.gp's metadata even when the registered task has the same
  ;; value, since their defaults have changed once, each with the value a file that does not
  ;; record it ran under (stored-task-settings).
  '((friction-model . force-limit)))

(define (stored-task-settings settings)
  "The task SETTINGS alist read back from a best.gp's (task-settings ...) metadata or a
checkpoint's header, with what a file written before a setting was recorded ran under:
friction-model force-limit when it is absent (stand-task and track-task took Coulomb friction
on 2026-12-18; every file written since records the model). Returns a new alist."
  (require-argument "stored-task-settings" (and (list? settings) (every pair? settings))
                    "the argument must be an alist of task settings" settings)
  (append settings (remove (lambda (entry) (assq (car entry) settings)) recorded-always)))

(define (settings-meta task)
  "TASK's simulator settings that differ from those of the task registered under its name (all
of them if none is), and always those of recorded-always, as (task-settings (KEY ENCODED) ...)
metadata, or '()."
  (let* ((base (and (task-name task) (find-task (task-name task))))
         (base-settings (if (and base (task-def base)) (task-settings base) '()))
         (changed (filter (lambda (e) (or (assq (car e) recorded-always)
                                          (not (equal? (assq (car e) base-settings) e))))
                          (task-settings task))))
    (if (null? changed)
        '()
        `((task-settings . ,(map (lambda (e) (list (car e) (cdr e))) changed))))))

(define* (best-meta entry task settings #:optional (more '()))
  "The metadata of the best of the generation of history ENTRY: (fitness F) (generation G)
(phase P) (seed S) (task NAME) (task-settings ...), enough for replay to rebuild the task and
score the run as evolve did, then MORE."
  (let ((f (assq-ref entry 'best)))
    `(,@(if (valid-fitness? f) `((fitness . ,f)) '())
      (generation . ,(assq-ref entry 'generation))
      (phase . ,(assq-ref entry 'phase))
      (seed . ,(assq-ref settings 'seed))
      ,@(task-meta task)
      ,@more)))

(define (task-meta task)
  "The metadata that names TASK for controller-task and replay: (meta-format 2), (task NAME),
when it has a name, the (task-settings ...) of settings-meta, and the figure, (creature-form
(creature NAME ...)), unless it is one every process knows (figure-text)."
  `((meta-format . ,meta-format)
    ,@(if (task-name task) `((task . ,(task-name task))) '())
    ,@(if (task-def task) (settings-meta task) '())
    ,@(let ((text (figure-text task))) (if text `((creature-form . ,(meta-text text))) '()))))

;;; The figure a file carries (docs/sim.md, "Files that stand alone")

(define known-figures
  ;; The creatures every process registers at its start (the Sims creature, with or without
  ;; stand-task's balance sensors, which are a task setting): a file over one of them need not
  ;; carry it.
  '(sims))

(define creature-texts
  ;; task definition -> the creature form text of its creature (computed once per task)
  (make-weak-key-hash-table))

(define (creature-text-of task)
  "The creature form text of the simulation task TASK's creature (creature->string), kept per
task definition."
  (let ((def (task-def task)))
    (or (hashq-ref creature-texts def)
        (let ((text (creature->string (task-creature task))))
          (hashq-set! creature-texts def text)
          text))))

(define (figure-text task)
  "The creature form text of TASK's figure, which evolve records in a best.gp's metadata and a
checkpoint's header so that the file stands alone; #f for an expression task and for a figure
every process knows (the Sims creature, with or without the balance sensors)."
  (and (task-def task)
       (not (memq (task-creature-name task) known-figures))
       (creature-text-of task)))

(define (controller-figure-text controller)
  "The creature form text CONTROLLER's metadata carries, (creature-form (creature ...)), or #f."
  (assoc-ref (%controller-meta controller) "creature-form"))

(define (task-with-figure task text)
  "TASK over the creature of the creature form TEXT (registered by name, as string->creature
does), or TASK itself when TEXT is #f, TASK is an expression task or its creature is that one
already. The name, fitness and settings of TASK are kept."
  (if (not (and text (task-def task)))
      task
      (let ((creature (string->creature text)))
        (if (string=? (creature->string creature) (creature-text-of task))
            task
            (task-with task #:creature creature)))))

(define*/checked (controller-task controller #:key (task #f) (who "controller-task"))
  "The task CONTROLLER (e.g. read from a best.gp) was evolved on: #:task, else the task
registered under its (task NAME) metadata, over the figure its (creature-form ...) metadata
carries, if any (docs/sim.md, \"Files that stand alone\"), with its (task-settings ...) applied
(through stored-task-settings: a file that does not record its friction model ran on
force-limit). A name that is not registered, no name and no #:task, or (without #:task) a task
whose DOFs are not the controller's are usage errors (#:who names the procedure in them)."
  (require-argument who (controller? controller) "the first argument must be a controller" controller)
  (require-argument who (or (not task) (task? task)) "#:task must be #f or a task" task)
  (let* ((meta (controller-meta controller))
         (name (assq-ref meta 'task))
         (base (or task (and name (find-task name))
                   (if name
                       (raise-usage-error who "the controller names the task ~a, which is not registered; register-task! it (load the script that defines it) or pass #:task"
                                          name)
                       (raise-usage-error who "the controller records no task (its task had no name, as track-task's); pass #:task, a task over its creature ~a"
                                          (controller-creature controller)))))
         ;; A file that carries its figure runs on it (a task-with variant of NAME over a BVH
         ;; or DeepMimic figure); a file that does not runs on the task's own.
         (base (task-with-figure base (controller-figure-text controller)))
         (decode (if (assq 'meta-format meta) identity legacy-setting))
         (written (map (lambda (item) (cons (car item) (decode (cadr item))))
                       (or (assq-ref meta 'task-settings) '())))
         ;; A file evolve wrote (it names its task or its settings) ran under what it records,
         ;; and a setting it does not record under the value of its time (stored-task-settings).
         (changes (if (or (assq 'task meta) (assq 'task-settings meta)) (stored-task-settings written) written)))
    (let ((t (if (and (pair? changes) (task-def base)) (task-with base #:settings changes) base)))
      (when (and (task-def t) (not task) (not (equal? (controller-dofs controller) (task-dofs t))))
        (raise-usage-error who "the controller is for creature ~a, but its task ~a is over ~a and the file does not carry its figure (no (creature-form ...) in its meta); pass #:task, a task over ~a"
                           (controller-creature controller) (or (task-name t) "(unnamed)") (task-creature-name t)
                           (controller-creature controller)))
      t)))

(define*/checked (replay file #:key (task #f))
  "Rebuild the task a best.gp FILE (written by evolve's #:out or write-result) was evolved on
(controller-task) and score the controller as evolve did; returns two values: the fitness and
the run record. The fitness is scored at the file's (phase P) (1.0 if absent); for a file
evolve wrote it equals the file's (fitness F) exactly."
  (require-argument "replay" (and (string? file) (not (string-null? file))) "the first argument must be a file name" file)
  (require-argument "replay" (or (not task) (task? task)) "#:task must be #f or a task" task)
  (let* ((c (read-controller file))
         (t (controller-task c #:task task #:who "replay"))
         (run (task-run t c))
         (phase (or (assq-ref (controller-meta c) 'phase) 1.0)))
    (let-values (((f terms) (score-named "replay" (format #f "the controller of ~a" file)
                                         (task-fitness t) (task-style-points t) run phase)))
      (values (if (real? f) (exact->inexact f) f) run))))
