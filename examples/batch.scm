;;; examples/batch.scm: a scripted sweep over seeds and tournament sizes (selection pressure,
;;; thesis 4.0.3) that writes a results table, out/batch/results.tsv, one row per run.
;;;
;;;   build/bin/evomotion examples/batch.scm [--pop N] [--generations N] [--seeds N]
;;;                       [--out DIR] [--overwrite | --resume] [--help]
;;;
;;; Each run writes its files and checkpoints into DIR/tTOURNAMENT-sSEED/; --resume continues
;;; every run of an interrupted sweep (a finished one ends at once), --overwrite starts afresh.
;;;
;;; (An earlier version swept the oversize policies of thesis 5.5 at evolve's default size
;;; limit of 200 nodes per genome; no child of these short runs outgrows it, so the policy
;;; never acted and every row was the same. The tournament size acts on every child.)
(use-modules (evomotion) (ice-9 format) (srfi srfi-1))

(define options
  (script-options "batch.scm" "A sweep over seeds and tournament sizes into a results table."
                  '((pop "N" count 60 "population size")
                    (generations "N" count 5 "generations")
                    (seeds "N" count 3 "seeds per tournament size (1 .. N)"))
                  #:out "out/batch"))
(define out (script-out options))
(define task (task-with walk-task #:max-steps 1000))

(define rows
  (append-map
   (lambda (tournament)
     (map (lambda (seed)
            (let* ((r (script-evolve options task #:name (format #f "t~a-s~a" tournament seed)
                                     #:pop (script-option options 'pop) #:generations (script-option options 'generations)
                                     #:seed seed #:tournament tournament #:progress #f))
                   (last (car (last-pair (result-history r)))))
              (format #t "tournament ~a seed ~a: best ~,4f (~,2f m)~%" tournament seed (result-best-fitness r)
                      (assq-ref last 'distance))
              (list tournament seed (result-best-fitness r) (assq-ref last 'distance) (assq-ref last 'mean)
                    (assq-ref last 'mean-size) (assq-ref last 'distinct))))
          (iota (script-option options 'seeds) 1)))
   '(2 5 10)))

(ensure-directory out)
(call-with-output-file (string-append out "/results.tsv")
  (lambda (port)
    (display "tournament\tseed\tbest\tdistance\tmean\tmean-size\tdistinct\n" port)
    (for-each (lambda (row) (display (string-join (map (lambda (v) (format #f "~a" v)) row) "\t") port)
                (newline port))
              rows)))
(format #t "wrote ~a/results.tsv~%" out)
