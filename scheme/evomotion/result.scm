;;; (evomotion result): what evolve and resume return, and the files write-result makes of it
;;; (best.gp, best.bvh, best.glb, stats.tsv, fitness.svg and .png, run.scm, report.html).
;;; (evomotion evolve) re-exports these names.
(define-module (evomotion result)
  #:use-module (evomotion errors)
  #:use-module (evomotion controllers)
  #:use-module (evomotion tasks)
  #:use-module (evomotion checkpoints)
  #:use-module (evomotion report)
  #:use-module (evomotion plots)
  #:use-module (evomotion statistics)
  #:use-module (srfi srfi-9)
  #:use-module (srfi srfi-9 gnu)
  #:use-module (ice-9 format)
  #:export (make-result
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
            write-result
            print-written))

(define-record-type <result>
  (make-result task settings generation population fitness history best best-fitness best-run
               best-terms complete? interrupted? best-ever best-ever-fitness)
  %result?
  (task %result-task)
  (settings %result-settings)
  (generation %result-generation)
  (population %result-population)
  (fitness %result-fitness)
  (history %result-history)
  (best %result-best)
  (best-fitness %result-best-fitness)
  (best-run %result-best-run)
  (best-terms %result-best-terms)
  (complete? %result-complete?)
  (interrupted? %result-interrupted?)
  (best-ever %result-best-ever)
  (best-ever-fitness %result-best-ever-fitness))

(define (result? obj)
  "True if OBJ is a result (what evolve and resume return)."
  (%result? obj))

(define-checked-accessors result? "a result (of evolve or resume)"
  (result-task %result-task "(result-task RESULT): the task evolved.")
  (result-settings %result-settings
   "(result-settings RESULT): the run's settings, an alist ((pop . N) (generations . N) (seed . N) ...).")
  (result-generation %result-generation "(result-generation RESULT): the last generation evaluated (from 0); #f if none was.")
  (result-population %result-population "(result-population RESULT): the last generation's population, a vector of controllers.")
  (result-fitness %result-fitness "(result-fitness RESULT): the last generation's fitness values, a vector (-inf.0 for invalid ones).")
  (result-history %result-history
   "(result-history RESULT): one alist per generation, oldest first (generation best mean median ...; docs/scheme.md, \"Evolve\").")
  (result-best %result-best
   "(result-best RESULT): the best controller of the last generation evaluated, with its metadata (fitness, generation, phase, seed, task); result-best-ever is the best of any generation.")
  (result-best-fitness %result-best-fitness "(result-best-fitness RESULT): the fitness of result-best, at its generation's phase.")
  (result-best-run %result-best-run "(result-best-run RESULT): result-best's run record (expression tasks: its value).")
  (result-best-terms %result-best-terms "(result-best-terms RESULT): result-best's raw style points, ((NAME . PENALTY) ...).")
  (result-complete? %result-complete? "(result-complete? RESULT): #t if every generation ran.")
  (result-interrupted? %result-interrupted? "(result-interrupted? RESULT): #t if Ctrl-C (or interrupt-evolution) stopped the run.")
  (result-best-ever %result-best-ever
   "(result-best-ever RESULT): the hall of fame, the best of every generation's best compared at full style points (phase 1), with its metadata; #:out writes it as best-ever.gp. #f if no generation was evaluated.")
  (result-best-ever-fitness %result-best-ever-fitness
   "(result-best-ever-fitness RESULT): result-best-ever's fitness at phase 1 (every style point at full weight), the value it was chosen by."))

(set-record-type-printer! <result>
  (lambda (r port)
    (format port "#<result ~a generation ~a best ~a~a>" (or (task-name (result-task r)) "(unnamed)")
            (result-generation r) (result-best-fitness r)
            (cond ((result-interrupted? r) " interrupted") ((result-complete? r) "") (else " stopped")))))

(define* (write-result result dir #:key (seconds #f) (threads #f))
  "(write-result RESULT DIR #:seconds #:threads): Write RESULT's best.gp, best-ever.gp (result-best-ever, when it has one), best.bvh (30 fps)
and best.glb (simulation tasks), stats.tsv,
fitness.svg and fitness.png (plot-run, from the stats.tsv read back) into DIR, then run.scm (SECONDS of wall
time, THREADS, task and settings) and report.html (the run report, docs/scheme.md)."
  (require-argument "write-result" (result? result) "the first argument must be a result (of evolve or resume)"
                    result)
  (require-argument "write-result" (and (string? dir) (not (string-null? dir)))
                    "the second argument must be a directory name" dir)
  (when (and (file-exists? dir) (not (eq? (stat:type (stat dir)) 'directory)))
    (raise-usage-error "write-result" "~s exists and is not a directory" dir))
  (ensure-directory dir)
  (write-stats (result-history result) (string-append dir "/stats.tsv"))
  (unless (null? (result-history result))
    (plot-run dir))
  (when (result-best result)
    (write-controller (result-best result) (string-append dir "/best.gp"))
    (when (result-best-ever result)
      (write-controller (result-best-ever result) (string-append dir "/best-ever.gp")
                        #:meta `((best-ever-fitness . ,(result-best-ever-fitness result)))))
    (when (task-def (result-task result))
      (export-bvh (result-best result) (result-task result) (string-append dir "/best.bvh"))
      (export-gltf (result-best result) (result-task result) (string-append dir "/best.glb")))
    (let ((status (cond ((result-interrupted? result) "interrupted") ((result-complete? result) "complete")
                        (else "stopped early"))))
      (write-run-info (string-append dir "/run.scm")
                      `((seconds . ,seconds) (threads . ,threads) (status . ,status)
                        (task . ,(task-name (result-task result))) (task-settings . ,(task-settings (result-task result)))
                        (settings . ,(result-settings result))))
      (write-run-report (string-append dir "/report.html") #:task (result-task result)
                        #:settings (result-settings result) #:history (result-history result)
                        #:best (result-best result) #:seconds seconds #:threads threads #:status status))))

(define* (print-written dir #:optional (port (current-output-port)))
  "Print on PORT the line that says what write-result wrote into DIR and what to open: the
files found there, report.html first (\"wrote out/walk/: report.html, best.gp, ...; open
out/walk/report.html in a browser\"). evolve and resume print it after #:out with #:progress #t."
  (require-argument "print-written" (and (string? dir) (not (string-null? dir))) "the first argument must be a directory name" dir)
  (require-argument "print-written" (output-port? port) "PORT must be an output port" port)
  (let* ((files (filter (lambda (f) (file-exists? (string-append dir "/" f)))
                        '("report.html" "best.gp" "best-ever.gp" "best.bvh" "best.glb" "stats.tsv" "fitness.svg" "run.scm")))
         (report? (member "report.html" files)))
    (format port "wrote ~a/: ~{~a~^, ~}~@[; open ~a in a browser~]~%" dir files
            (and report? (string-append dir "/report.html")))))
