;;; Appendix A's fitness, map-range and the phase, on run records made by hand.
(use-modules (srfi srfi-64) (srfi srfi-1) (srfi srfi-11) (evomotion) (harness))

(test-begin "fitness")

(test-group "map-range (UTIL::mapValues)"
  (test-equal 2 (map-range 10 20 0 4 0))
  (test-equal "low end" 0 (map-range 0 20 0 4 0))
  (test-equal "not clamped above" 8 (map-range 40 20 0 4 0))
  (test-equal "not clamped below" -1 (map-range -5 20 0 4 0))
  (test-equal "reversed output range" 1/4 (map-range 1/2 1 -1 0 1))
  (test-equal "symmetric range" 0 (map-range 0 20 -20 1 -1)))

(test-group "gritz-phase (equation 4.2)"
  (test-equal 0.0 (gritz-phase 0 50))
  (test-approximate 0.5 (gritz-phase 25 100) 1e-15)
  (test-approximate (sqrt 0.98) (gritz-phase 49 50) 1e-15)
  (test-equal 1.0 (gritz-phase 3 0))
  (test-equal 0.7 ((constant-phase 0.7) 3 10)))

;; Not failed; final z 10 (base 2); max y 2.5 with body height 2 (height 0.5); max x 4
;; (axis 0.2); min-forward 0.5 (direction 0.25); 1250 of 2500 steps (early exit 0.5).
(define run
  (make-run-record #:steps 1250 #:final-position #(1 1 10) #:max-position #(4 2.5 10)
                   #:min-forward 0.5 #:max-steps 2500 #:body-height 2))

(test-group "appendix A on a crafted record"
  (test-equal "base fitness" 2.0 (thesis-base-fitness run 0.5))
  (let ((terms (thesis-terms run)))
    (test-equal 0 (assq-ref terms 'failed))
    (test-approximate -0.5 (assq-ref terms 'height) 1e-12)
    (test-approximate -0.2 (assq-ref terms 'axis) 1e-12)
    (test-approximate -0.25 (assq-ref terms 'direction) 1e-12)
    (test-approximate -0.5 (assq-ref terms 'early-exit) 1e-12))
  (test-approximate "fitness = 2 - 1.45 * phase" 1.275 (thesis-fitness run 0.5) 1e-12)
  (test-approximate "phase 0: distance only" 2.0 (thesis-fitness run 0) 1e-12)
  (test-approximate "phase 1" 0.55 (thesis-fitness run 1) 1e-12))

(test-group "appendix A's special cases"
  (test-equal "failed run: 0 + -5 * phase" -1.25
    (thesis-fitness (make-run-record #:failed #t #:final-position #(0 0 15) #:steps 3) 0.25))
  (test-approximate "off axis both ways: |axis|" -1.5
    (assq-ref (thesis-terms (make-run-record #:max-position #(-30 1 0) #:steps 2500)) 'axis) 1e-12)
  (test-approximate "staying low is a bonus (maxY below the body height)" 1.0
    (assq-ref (thesis-terms (make-run-record #:max-position #(0 1 0) #:steps 2500)) 'height) 1e-12)
  (test-approximate "facing backwards at some point: direction 1" -1.0
    (assq-ref (thesis-terms (make-run-record #:min-forward -1 #:steps 2500)) 'direction) 1e-12)
  (test-approximate "a full run has no early-exit penalty" 0.0
    (assq-ref (thesis-terms (make-run-record #:steps 2500)) 'early-exit) 1e-12)
  (test-approximate "positions relative to the scene offset (the beam)" 2.0
    (thesis-base-fitness (make-run-record #:final-position #(0 1 10) #:scene-offset #(0 1 0)) 1)
    1e-12)
  (test-approximate "height on the beam measured from its top" -0.5
    (assq-ref (thesis-terms (make-run-record #:max-position #(0 3.5 0) #:scene-offset #(0 1 0)
                                             #:steps 2500))
              'height)
    1e-12))

(test-group "style points"
  (test-equal '(failed height axis direction early-exit) (map car thesis-style-points))
  (let-values (((total terms) (score thesis-base-fitness thesis-style-points run 0.5)))
    (test-equal "base + phased style points = appendix A" (thesis-fitness run 0.5) total)
    (test-equal (map car thesis-style-points) (map car terms)))
  (let-values (((total terms) (score (lambda (r p) 10) `((a . ,(lambda (r) -2)) (b . ,(lambda (r) -4))) run 0.5)))
    (test-equal "user style points are phased" 7.0 total)
    (test-equal '((a . -2) (b . -4)) terms))
  (let-values (((total terms) (score (lambda (r p) (* 3 p)) '() run 0.5)))
    (test-equal "no style points: the fitness alone" 1.5 total)
    (test-equal '() terms)))

(test-group "default-terms: appendix A with the height term a penalty only"
  (test-approximate "staying low is no bonus" 0.0
    (assq-ref (default-terms (make-run-record #:max-position #(0 1 0) #:steps 2500)) 'height) 1e-12)
  (test-approximate "rising above the body height is penalised as in appendix A" -0.5
    (assq-ref (default-terms run) 'height) 1e-12)
  (test-equal "the other terms are appendix A's"
    (alist-delete 'height (thesis-terms run)) (alist-delete 'height (default-terms run)))
  (test-approximate "a run that crossed the beam is not charged for ending early" 0.0
    (assq-ref (default-terms (make-run-record #:exit-reason 'crossed #:steps 1000 #:max-steps 2500)) 'early-exit)
    1e-12)
  (test-approximate "appendix A charges it" -0.6
    (assq-ref (thesis-terms (make-run-record #:exit-reason 'crossed #:steps 1000 #:max-steps 2500)) 'early-exit)
    1e-12)
  (test-approximate "any other early exit is charged as in appendix A" -0.6
    (assq-ref (default-terms (make-run-record #:exit-reason 'inactive #:steps 1000 #:max-steps 2500)) 'early-exit)
    1e-12)
  (test-equal "a failed run scores only the failure"
    (thesis-terms (make-run-record #:exit-reason 'non-finite #:failed #t))
    (default-terms (make-run-record #:exit-reason 'non-finite #:failed #t)))
  (test-equal "style points list the same terms in the same order"
    (map car thesis-style-points) (map car default-style-points))
  (let ((low (make-run-record #:final-position #(0 1 5) #:max-position #(0 1 5) #:steps 2500
                              #:max-steps 2500 #:body-height 2)))
    (test-approximate "default-fitness of a complete low run is its base" 1.0
      (default-fitness low 0.5) 1e-12)
    (test-assert "thesis-fitness rewards the same low run more" (> (thesis-fitness low 0.5) (default-fitness low 0.5)))
    (let-values (((f terms) (score thesis-base-fitness default-style-points low 0.5)))
      (test-approximate "score with default-style-points is default-fitness" (default-fitness low 0.5) f 1e-12))))

(test-group "run records"
  (test-equal 1250 (run-steps run))
  (test-equal 'completed (run-exit-reason run))
  (test-equal #f (run-failed? run))
  (test-equal #(1.0 1.0 10.0) (run-final-position run))
  (test-equal #(0.0 0.0 0.0) (run-min-position run))
  (test-equal 1.0 (run-min-up run))
  (test-equal 2500 (run-max-steps run))
  (test-equal 'too-fast (run-exit-reason (make-run-record #:exit-reason 'too-fast)))
  (test-equal '(3 0 1) (run-ground-contacts (make-run-record #:ground-contacts '(3 0 1))))
  (test-assert (run=? run (make-run-record #:steps 1250 #:final-position '(1 1 10) #:max-position '(4 2.5 10)
                                           #:min-forward 0.5)))
  (test-assert (not (run=? run (make-run-record #:steps 1251))))
  (test-equal "unknown exit reason" 'evomotion-usage-error
    (car (condition-of (lambda () (make-run-record #:exit-reason 'flew-away)))))
  (test-equal "bad position" 'evomotion-usage-error
    (car (condition-of (lambda () (make-run-record #:final-position #(1 2))))))
  ;; Real and position fields must be finite, as the field parser says (it did not check).
  (for-each
   (lambda (field)
     (let ((c (condition-of (lambda () (apply make-run-record field)))))
       (test-equal (format #f "~s is refused: a usage error" field) 'evomotion-usage-error (car c))
       (test-assert (format #f "~s: the message says finite" field)
         (string-contains (call-with-output-string (lambda (p) (write (cdr c) p))) "must be finite"))))
   '((#:energy +inf.0) (#:min-up +nan.0) (#:body-height -inf.0) (#:min-target-distance +nan.0)
     (#:final-position #(0 +inf.0 0)) (#:scene-offset (0 0 +nan.0))))
  (test-equal "a finite energy is kept" 2.5 (run-energy (make-run-record #:energy 2.5))))

(test-group "sort-fitness"
  (let* ((values (append '(0.0 -0.0 1.5 -2.25 0.0 1.5 -0.0 1e300 -1e300)
                         (map (lambda (i) (exact->inexact (/ (- (modulo (* i 7919) 1000) 500) 7))) (iota 500))))
         (sorted (sort-fitness values)))
    (test-equal "exactly (sort VALUES <), signed zeros in their original order" (sort values <) sorted)
    (test-assert "the zeros' signs as sort leaves them (equal? tells 0.0 from -0.0)"
      (equal? (filter zero? (sort values <)) (filter zero? sorted)))
    (test-assert "ascending" (apply <= sorted))
    (test-equal "the input is not changed" 509 (length values))
    (test-equal '() (sort-fitness '())))
  (test-equal "an exact number is a wrong-type-arg" 'wrong-type-arg
    (car (condition-of (lambda () (sort-fitness '(1.0 2))))))
  (test-equal "NaN is a wrong-type-arg" 'wrong-type-arg
    (car (condition-of (lambda () (sort-fitness (list 1.0 +nan.0))))))
  (test-equal "an infinity is a wrong-type-arg" 'wrong-type-arg
    (car (condition-of (lambda () (sort-fitness (list 1.0 -inf.0)))))))

(test-group "generation statistics: mean and median as the sorted list's"
  ;; generation-entry's mean and median come from %fitness-mean-median (C++) when the valid
  ;; values are flonums: the same values as the Scheme computation over (sort-fitness VALID),
  ;; the ascending sum from the smallest over N and the middle value or the mean of the two.
  (define mean-median (@@ (evomotion statistics) mean-median))
  (define (by-scheme fitness)
    (let* ((valid (sort-fitness (filter (lambda (f) (and (real? f) (not (nan? f)) (not (inf? f))))
                                        (vector->list fitness))))
           (n (length valid)))
      (list n (if (zero? n) 0.0 (/ (apply + valid) n))
            (exact->inexact
             (cond ((zero? n) 0.0)
                   ((odd? n) (list-ref valid (quotient n 2)))
                   (else (/ (+ (list-ref valid (- (quotient n 2) 1)) (list-ref valid (quotient n 2))) 2)))))))
  (define (both fitness) (call-with-values (lambda () (mean-median fitness)) list))
  (let ((cases (list (vector 0.1 0.2 0.3 1e16 -1e16 0.7)
                     (vector -inf.0 -0.0 0.0 -3.5 +nan.0 2.25 -inf.0)
                     (vector 1e-300 -1e300 3.0)
                     (vector -inf.0 -inf.0)
                     (vector)
                     (list->vector (map (lambda (i) (/ (- (* i 7919) 5000) 37.0)) (iota 501))))))
    (for-each (lambda (fitness)
                (let ((got (both fitness)) (want (by-scheme fitness)))
                  (test-assert (format #f "~a" fitness)
                    (and (= (car got) (car want))
                         (eqv? (cadr got) (cadr want)) (eqv? (caddr got) (caddr want))))))
              cases)))

(test-exit "fitness")
