;;; examples/batch.scm: a scripted sweep over seeds and oversize policies (thesis 5.5) that
;;; writes a results table, out/batch/results.tsv, one row per run.
;;;
;;;   build/bin/evomotion examples/batch.scm [--pop N] [--generations N] [--seeds N]
;;;                                          [--max-size N] [--out DIR]
;;;
;;; The policy only acts on a child whose genome outgrows the size limit. At evolve's default
;;; limit of 200 nodes no child of these short runs ever does, so every policy would give the
;;; same rows; at --max-size 16 (the default here) crossover makes oversized children from
;;; generation 1 on, and the policies give different runs.
(use-modules (evomotion) (ice-9 getopt-long) (ice-9 format) (srfi srfi-1))

(define options
  (getopt-long (command-line)
               '((pop (value #t)) (generations (value #t)) (seeds (value #t)) (max-size (value #t))
                 (out (value #t)))))
(define (number-option name default)
  (let ((v (option-ref options name #f))) (if v (string->number v) default)))
(define out (option-ref options 'out "out/batch"))
(define task (task-with walk-task #:max-steps 1000))

(define rows
  (append-map
   (lambda (oversize)
     (map (lambda (seed)
            (let* ((r (evolve task #:pop (number-option 'pop 60) #:generations (number-option 'generations 5)
                              #:seed seed #:oversize oversize #:max-size (number-option 'max-size 16)
                              #:init-max 4 #:progress #f))
                   (last (begin
                           ;; Ctrl-C from the REPL: a truncated run is not a result (outside it
                           ;; the program has already exited with status 130).
                           (when (result-interrupted? r)
                             (format #t "interrupted; results.tsv not written~%")
                             (exit 130))
                           (car (last-pair (result-history r))))))
              (format #t "oversize ~a seed ~a: best ~,4f~%" oversize seed (result-best-fitness r))
              (list oversize seed (result-best-fitness r) (assq-ref last 'mean)
                    (assq-ref last 'mean-size) (assq-ref last 'distinct))))
          (iota (number-option 'seeds 3) 1)))
   '(koza regenerate mixed)))

(ensure-directory out)
(call-with-output-file (string-append out "/results.tsv")
  (lambda (port)
    (display "oversize\tseed\tbest\tmean\tmean-size\tdistinct\n" port)
    (for-each (lambda (row) (display (string-join (map (lambda (v) (format #f "~a" v)) row) "\t") port)
                (newline port))
              rows)))
(format #t "wrote ~a/results.tsv~%" out)
