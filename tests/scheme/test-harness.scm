;;; The suites' own helpers (harness): test-raises passes only for the expected condition key,
;;; where Guile 3.0.8's SRFI-64 test-error passes for any exception.
(use-modules (srfi srfi-64) (evomotion) (harness))

(test-begin "harness")

(define (outcome thunk)
  "Run THUNK, which runs one SRFI-64 test, under a runner of its own; return (PASSES FAILS)."
  (let ((runner (test-runner-null)))
    (test-with-runner runner
      (test-begin "inner")
      (thunk)
      (test-end "inner"))
    (list (test-runner-pass-count runner) (test-runner-fail-count runner))))

(define (bad-genome) (string->genome "(+ 1"))           ; an evomotion-parse-error
(define (bad-argument) (evolve 5))                        ; an evomotion-usage-error

(test-group "condition-key"
  (test-eq 'evomotion-parse-error (condition-key bad-genome))
  (test-eq 'evomotion-usage-error (condition-key bad-argument))
  (test-eq 'no-error (condition-key (lambda () 1))))

(test-group "test-raises"
  (test-equal "passes for the expected key" '(1 0)
    (outcome (lambda () (test-raises "parse" 'evomotion-parse-error (bad-genome)))))
  (test-equal "fails for another key" '(0 1)
    (outcome (lambda () (test-raises "parse" 'evomotion-usage-error (bad-genome)))))
  (test-equal "fails when nothing is raised" '(0 1)
    (outcome (lambda () (test-raises "nothing" 'evomotion-usage-error (+ 1 2)))))
  ;; Why the helper exists: this Guile's test-error passes for the wrong key. If a later Guile
  ;; fixes it, this expectation fails and the helper can go.
  (test-equal "Guile 3.0.8's test-error passes for the wrong key" '(1 0)
    (outcome (lambda () (test-error "parse" 'evomotion-usage-error (bad-genome))))))

(test-exit "harness")
