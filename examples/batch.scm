;;; examples/batch.scm: a scripted sweep over seeds and tournament sizes (selection pressure,
;;; thesis 4.0.3) that writes a results table, out/batch/results.tsv, one row per run.
;;;
;;;   build/bin/evomotion examples/batch.scm [--pop N] [--generations N] [--seeds N] [--out DIR]
;;;
;;; (An earlier version swept the oversize policies of thesis 5.5 at evolve's default size
;;; limit of 200 nodes per genome; no child of these short runs outgrows it, so the policy
;;; never acted and every row was the same. The tournament size acts on every child.)
(use-modules (evomotion) (ice-9 getopt-long) (ice-9 format) (srfi srfi-1))

(define options
  (getopt-long (command-line)
               '((pop (value #t)) (generations (value #t)) (seeds (value #t)) (out (value #t)))))
(define (number-option name default)
  (let ((v (option-ref options name #f))) (if v (string->number v) default)))
(define out (option-ref options 'out "out/batch"))
(define task (task-with walk-task #:max-steps 1000))

(define rows
  (append-map
   (lambda (tournament)
     (map (lambda (seed)
            (let* ((r (evolve task #:pop (number-option 'pop 60) #:generations (number-option 'generations 5)
                              #:seed seed #:tournament tournament #:progress #f))
                   (last (begin
                           ;; Ctrl-C from the REPL: a truncated run is not a result (outside it
                           ;; the program has already exited with status 130).
                           (when (result-interrupted? r)
                             (format #t "interrupted; results.tsv not written~%")
                             (exit 130))
                           (car (last-pair (result-history r))))))
              (format #t "tournament ~a seed ~a: best ~,4f (~,2f m)~%" tournament seed (result-best-fitness r)
                      (assq-ref last 'distance))
              (list tournament seed (result-best-fitness r) (assq-ref last 'distance) (assq-ref last 'mean)
                    (assq-ref last 'mean-size) (assq-ref last 'distinct))))
          (iota (number-option 'seeds 3) 1)))
   '(2 5 10)))

(ensure-directory out)
(call-with-output-file (string-append out "/results.tsv")
  (lambda (port)
    (display "tournament\tseed\tbest\tdistance\tmean\tmean-size\tdistinct\n" port)
    (for-each (lambda (row) (display (string-join (map (lambda (v) (format #f "~a" v)) row) "\t") port)
                (newline port))
              rows)))
(format #t "wrote ~a/results.tsv~%" out)
