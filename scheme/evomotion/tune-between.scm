;;; (evomotion tune-between): the constant tune of evolve's #:tune-every between a
;;; generation's breeding and the next evaluation (docs/tuning-constants.md).
(define-module (evomotion tune-between)
  #:use-module (evomotion primitives)
  #:use-module (evomotion controllers)
  #:use-module (evomotion edits)
  #:use-module (evomotion tasks)
  #:use-module (evomotion tune)
  #:use-module (srfi srfi-11)
  #:use-module (ice-9 format)
  #:export (tune-into
            tune-entry))

;;; Constant tuning between generations (#:tune-every K; docs/tuning-constants.md): the best of
;;; generation G, when G + 1 is a multiple of K, is tuned (tune-search) and replaces slot 0 of
;;; generation G + 1 (the first elite's, a copy of that best when #:elitism >= 1). The tune is
;;; a pure function of the population, the run's seed and G: its seed is (%tune-seed SEED G),
;;; its phase generation G + 1's, so a resumed run repeats it exactly.

;; tune's search without its interrupt handling (the loop's own) and without the metadata of
;; a tuned controller (a population member carries none).
(define tune-search (@@ (evomotion tune) tune-search))

(define (tune-into task settings g pop entry children origins threads progress?)
  "(CHILDREN . ORIGINS), the population bred from generation G (POP, whose history ENTRY names
its best) and what %breed said of it, with the tune of #:tune-every in slot 0 when it is due
after G; #f if Ctrl-C (or interrupt-evolution) stopped the tune. Slot 0's origin becomes
#(tuned BEST -1 0 0 0 0 REPORT), REPORT the alist tune-entry adds to the history entry of
generation G + 1 (lineage-add! reads the first seven fields)."
  (let ((k (assq-ref settings 'tune-every)))
    (if (not (and k (zero? (modulo (+ g 1) k))))
        (cons children origins)
        (let* ((best-index (assq-ref entry 'best-index))
               (best (vector-ref pop best-index))
               (t (task-at task settings (+ g 1)))
               (n (length (controller-constants best)))
               (budget (assq-ref settings 'tune-evaluations))
               (lam (and (> n 0) (assq-ref (cmaes-parameters n) 'lambda))))
          (cond ((not lam)
                 (when progress? (format #t "tune after generation ~a: the best has no constants: not tuned~%" g))
                 (cons children origins))
                ((< budget (+ 1 lam))
                 (when progress?
                   (format #t "tune after generation ~a: ~a evaluations cannot tune the best's ~a constants (at least ~a): not tuned~%"
                           g budget n (+ 1 lam)))
                 (cons children origins))
                (else
                 (let-values (((tuned record)
                               (tune-search best t #:evaluations budget #:seed (%tune-seed (assq-ref settings 'seed) g)
                                            #:sigma 0.2 #:sigma-scale 'relative #:sigma-floor 0.1 #:popsize 0
                                            #:bounds #f #:target #f #:stagnation #t
                                            #:phase ((task-phase t) (+ g 1) (assq-ref settings 'generations))
                                            #:threads threads #:progress #f)))
                   (cond ((eq? (tuning-stop record) 'interrupted) #f)
                         (else
                          (when progress?
                            (format #t "tune after generation ~a: ~a constants, ~a -> ~a in ~a evaluations (~a)~%"
                                    g n (tuning-start-fitness record) (tuning-fitness record)
                                    (tuning-evaluations record) (tuning-stop record)))
                          (let ((v (vector-copy children)) (os (vector-copy origins)))
                            (vector-set! v 0 tuned)
                            (vector-set! os 0 (vector 'tuned best-index -1 0 0 0 0
                                                      `((from . ,(tuning-start-fitness record))
                                                        (to . ,(tuning-fitness record))
                                                        (constants . ,n)
                                                        (evaluations . ,(tuning-evaluations record))
                                                        (stop . ,(tuning-stop record)))))
                            (cons v os)))))))))))

(define (tune-entry entry origins)
  "ENTRY with (tune (from . F) (to . F) (constants . N) (evaluations . N) (stop . WHY)) added
when slot 0 of the population ORIGINS describes holds a tuned controller (tune-into)."
  (let ((o (and origins (vector-ref origins 0))))
    (if (and o (= (vector-length o) 8) (eq? (vector-ref o 0) 'tuned))
        (append entry `((tune . ,(vector-ref o 7))))
        entry)))
