;;; (evomotion experiment): the thesis's XML formats and its command-line experiment (4.0.9).
;;;
;;;   evomotion --config FILE.xml --out DIR [--resume]
;;; reads the appendix D configuration, evolves the walk task with its settings through the
;;; same evolve as scripts, and writes into DIR: best.gp, best.xml (appendix B), best.bvh,
;;; stats.tsv and checkpoints/. --resume continues DIR/checkpoints with the same config.
(define-module (evomotion experiment)
  #:use-module (evomotion primitives)
  #:use-module (evomotion errors)
  #:use-module (evomotion operators)
  #:use-module (evomotion controllers)
  #:use-module (evomotion tasks)
  #:use-module (evomotion checkpoints)
  #:use-module (evomotion evolve)
  #:use-module (ice-9 format)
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

(define* (read-controller-xml file #:key (task walk-task))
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

(define* (run-config-experiment file out #:key (resume? #f) (threads 0) (pop #f) (generations #f)
                                (seed #f))
  "Run the experiment of the appendix D config FILE into the directory OUT (see the module
comment); returns the result. #:pop and #:generations, when given, override the config's
population and generations, #:seed the seed (default 1); #:threads as in evolve. With
#:resume? only #:generations and #:threads apply (they extend the run and set the workers)."
  (let* ((config (let ((c (read-thesis-config file)))
                   (append (if pop `((population . ,pop)) '())
                           (if generations `((generations . ,generations)) '())
                           c)))
         (task (config->task config))
         (checkpoints (string-append out "/checkpoints")))
    (for-each (lambda (w) (format #t "warning: ~a~%" w)) (assq-ref config 'warnings))
    (format #t "config ~a: population ~a, ~a generations, operators ~a, ~a steps~%" file
            (assq-ref config 'population) (assq-ref config 'generations) (assq-ref config 'operators)
            (assq-ref config 'max-steps))
    (let ((result (if resume?
                      (resume checkpoints #:task task #:threads threads #:out out #:generations generations)
                      (evolve task #:pop (assq-ref config 'population) #:generations (assq-ref config 'generations)
                              #:tournament (assq-ref config 'tournament) #:crossover (assq-ref config 'crossover)
                              #:mutation (assq-ref config 'mutation) #:limit (assq-ref config 'limit)
                              #:max-size (assq-ref config 'max-size) #:threads threads #:seed (or seed 1)
                              #:checkpoint checkpoints #:out out))))
      (when (result-best result)
        (write-controller-xml (result-best result) (string-append out "/best.xml")))
      (format #t "best fitness ~a; wrote ~a/best.gp, best.xml, best.bvh, stats.tsv~%" (result-best-fitness result) out)
      result)))
