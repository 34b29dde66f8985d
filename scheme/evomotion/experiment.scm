;;; (evomotion experiment): the thesis's XML formats and its command-line experiment (4.0.9).
;;;
;;;   evomotion --config FILE.xml --out DIR [--resume] [--view] [--xml-backups]
;;; reads the appendix D configuration, evolves thesis-walk-task with its settings and the rest
;;; of thesis-breeding (the config's tournament, rates and limit win) through the same evolve
;;; as scripts, and writes into DIR: best.gp, best.xml (appendix B), best.bvh,
;;; stats.tsv and checkpoints/. --resume continues DIR/checkpoints with the same config.
;;; --view shows each generation's best in the live viewer while the run goes on (4.0.9: "When
;;; the system initiates a simple OpenGL viewer is used for display"); --xml-backups writes
;;; each generation's whole population as appendix B XML beside its checkpoint (4.0.9: "the
;;; complete current generation of controllers are written to file at the end of each
;;; generation"), DIR/checkpoints/population-NNNNNN.xml, the newest 3 kept as the checkpoints are.
(define-module (evomotion experiment)
  #:use-module (evomotion primitives)
  #:use-module (evomotion errors)
  #:use-module (evomotion operators)
  #:use-module (evomotion controllers)
  #:use-module (evomotion tasks)
  #:use-module (evomotion breeding)
  #:use-module (evomotion checkpoints)
  #:use-module (evomotion evolve)
  #:use-module (ice-9 format)
  #:use-module ((srfi srfi-1) #:select (append-map find lset=))
  #:export (read-thesis-config
            read-controller-xml
            write-controller-xml
            config->task
            run-config-experiment))

(define (read-thesis-config file)
  "Read the appendix D configuration FILE into an alist: generations, population, tournament,
crossover, mutation, limit ('size or 'depth), max-size, operators (symbols), gravity,
max-steps, and warnings (strings: discarded operators, defaulted or unknown elements).
Malformed XML raises an evomotion-parse-error with the line."
  (%read-thesis-config file))

(define*/checked (read-controller-xml file #:key (task walk-task))
  "Read the appendix B controller FILE for TASK's creature and operator set. Returns the
controller; warnings (size or parent mismatches) are printed on the current output port."
  (call-with-values (lambda () (%read-controller-xml file (task-operators task) (task-creature-name task)))
    (lambda (controller warnings)
      (for-each (lambda (w) (format #t "warning: ~a~%" w)) warnings)
      controller)))

(define (write-controller-xml controller file)
  "Write CONTROLLER to FILE as appendix B XML (atomically), each GENOME with a dof attribute."
  (%write-controller-xml controller file))

(define (config->task config)
  "thesis-walk-task (the thesis's physics, appendix F) with CONFIG's operators, gravity and
max-steps, registered as 'config-task."
  (let ((task (task-with thesis-walk-task #:name 'config-task #:operators (assq-ref config 'operators)
                         #:gravity (assq-ref config 'gravity) #:max-steps (assq-ref config 'max-steps))))
    (register-task! task)))

;; config-task is registered from the start, so that (resume "DIR/checkpoints") of a --config
;; run finds it in any process: thesis-walk-task under that name. The checkpoint's operators,
;; gravity and max-steps (its (operators ...) and task settings) make it the config's task.
(register-task! (task-with thesis-walk-task #:name 'config-task))

(define (config-differences config header)
  "The settings in which the appendix D CONFIG differs from a checkpoint's HEADER, as strings
\"NAME CONFIG-VALUE (checkpoint: VALUE)\". The population and generations are not compared:
--pop and --generations override the config's at a run's start, and the run keeps its own
(resume's #:generations extends it)."
  (let ((settings (or (assq-ref header 'settings) '()))
        (task-settings (or (assq-ref header 'task-settings) '())))
    (define (differ name new old)
      (if (and (real? new) (real? old) (= new old)) '()
          (if (equal? new old) '() (list (format #f "~a ~s (checkpoint: ~s)" name new old)))))
    (append
     (append-map (lambda (key setting)
                   (differ key (assq-ref config key) (assq-ref settings setting)))
                 '(tournament crossover mutation limit max-size)
                 '(tournament crossover mutation limit max-size))
     (differ 'max-steps (assq-ref config 'max-steps) (assq-ref task-settings 'max-steps))
     (let ((g (assq-ref task-settings 'gravity)))
       (differ 'gravity (assq-ref config 'gravity)
               (cond ((and (vector? g) (= (vector-length g) 3)) (vector-ref g 1))
                     ((and (list? g) (= (length g) 3)) (cadr g))
                     (else g)))))))

(define (checkpoint-operators file)
  "The operator names of the first controller in checkpoint FILE (its (operators ...) form), as
symbols, or #f when it has none."
  (call-with-input-file file
    (lambda (port)
      (let loop ()
        (let ((form (read port)))
          (cond ((eof-object? form) #f)
                ((and (pair? form) (eq? (car form) 'controller))
                 (let ((ops (find (lambda (f) (and (pair? f) (eq? (car f) 'operators))) (cdr form))))
                   (and ops (cdr ops))))
                (else (loop))))))
    #:encoding "UTF-8"))

(define (operator-differences config file)
  "A list of one string naming the operator sets when CONFIG's operators and those of the
controllers in checkpoint FILE are not the same set, else '()."
  (let ((new (assq-ref config 'operators)) (old (checkpoint-operators file)))
    (if (or (not old) (lset= eq? new old))
        '()
        (list (format #f "operators ~a (checkpoint: ~a)" new old)))))

(define (check-config-resume file config checkpoints)
  "Raise a usage error unless CHECKPOINTS holds a run whose settings are CONFIG's: --resume
continues the checkpointed run with its own settings, so a config that says otherwise is
refused, naming the differences."
  (let ((files (checkpoint-files checkpoints)))
    (when (null? files)
      (raise-usage-error "--resume" "~a holds no checkpoints to resume" checkpoints))
    (let ((diffs (append (config-differences config (checkpoint-header (car files)))
                         (operator-differences config (car files)))))
      (unless (null? diffs)
        (raise-usage-error "--resume" "the config ~a differs from the checkpointed run in ~a: ~a; resume with the config the run started with, or start a new run into another --out directory"
                           file checkpoints (string-join diffs ", "))))))

(define xml-backups-kept 3)  ; as many as evolve keeps checkpoints (#:keep's default)

(define (xml-backup-hook dir)
  "An #:on-generation hook writing each generation's population to DIR/population-NNNNNN.xml
(appendix B), keeping the newest xml-backups-kept."
  (lambda (entry population)
    (let* ((g (assq-ref entry 'generation))
           (name (lambda (k) (format #f "~a/population-~6,'0d.xml" dir k))))
      (ensure-directory dir)
      (%write-controllers-xml population (name g))
      (let ((old (name (- g xml-backups-kept))))
        (when (file-exists? old) (delete-file old)))
      #f)))

(define* (run-config-experiment file out #:key (resume? #f) (threads 0) (overwrite? #f) (pop #f)
                                (generations #f) (seed #f) (view #f) (xml-backups #f))
  "(run-config-experiment FILE OUT #:resume? #:overwrite? #:threads #:pop #:generations #:seed #:view #:xml-backups): Run the experiment of the appendix D config FILE into the directory OUT (see the module
comment); returns the result. #:pop and #:generations, when given, override the config's
population and generations, #:seed the seed (default 1); #:threads as in evolve; #:view #t
shows each generation's best in the live viewer (--view); #:xml-backups #t writes each
generation's population as appendix B XML beside the checkpoints (--xml-backups). Without
RESUME?, OUT/checkpoints must hold no checkpoints (unless OVERWRITE?, --overwrite); with it,
the config must have the checkpointed run's settings but its population and generations (the
run keeps its own), and only #:generations and #:threads apply (they extend the run and set
the workers)."
  (let* ((base (read-thesis-config file))
         (config (append (if pop `((population . ,pop)) '())
                         (if generations `((generations . ,generations)) '())
                         base))
         (task (config->task config))
         (checkpoints (string-append out "/checkpoints")))
    (if resume?
        ;; the run's own population and generations stand (a run started with --generations 2
        ;; resumes, and --generations 5 extends it)
        (check-config-resume file base checkpoints)
        (unless (or overwrite? (null? (checkpoint-files checkpoints)))
          (raise-usage-error "--config" "~a already holds the checkpoints of a run: add --resume to continue it, --overwrite to replace it, or choose another --out directory"
                             checkpoints)))
    (for-each (lambda (w) (format #t "warning: ~a~%" w)) (assq-ref config 'warnings))
    (let ((run (and resume? (assq-ref (checkpoint-header (car (checkpoint-files checkpoints))) 'settings))))
      (format #t "config ~a: population ~a, ~a generations, operators ~a, ~a steps~%" file
              (if run (assq-ref run 'pop) (assq-ref config 'population))
              (if (and run (not generations)) (assq-ref run 'generations) (assq-ref config 'generations))
              (assq-ref config 'operators) (assq-ref config 'max-steps)))
    (let ((result (if resume?
                      (resume checkpoints #:task task #:threads threads #:out out #:generations generations
                              #:view view #:on-generation (and xml-backups (xml-backup-hook checkpoints)))
                      (evolve task #:breeding thesis-breeding
                              #:pop (assq-ref config 'population) #:generations (assq-ref config 'generations)
                              #:tournament (assq-ref config 'tournament) #:crossover (assq-ref config 'crossover)
                              #:mutation (assq-ref config 'mutation) #:limit (assq-ref config 'limit)
                              #:max-size (assq-ref config 'max-size) #:threads threads #:seed (or seed 1)
                              #:checkpoint checkpoints #:overwrite overwrite? #:out out #:view view
                              #:on-generation (and xml-backups (xml-backup-hook checkpoints))))))
      (when (result-best result)
        (write-controller-xml (result-best result) (string-append out "/best.xml")))
      (format #t "best fitness ~a; wrote ~a/best.gp, best.xml, best.bvh, stats.tsv~%" (result-best-fitness result) out)
      result)))
