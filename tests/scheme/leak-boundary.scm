;;; tests/scheme/leak-boundary.scm: errors through the C++/Scheme boundary, COUNT times each
;;; (the environment's EVO_LEAK_COUNT, default 1000), for the leak check tools/leak-check,
;;; which runs this file (and test-errors.scm) in the evomotion executable under valgrind.
;;; Each case asserts that every one of its COUNT errors arrived as the expected condition, so
;;; a leak-free run that raised nothing cannot pass. Not named test-*.scm: plain ctest runs
;;; test-errors.scm already; this is the leak check's own load.
;;;
;;; C++ -> Scheme: a ParseError (unknown operator in genome text; a bad .gp file, naming the
;;; file), a UsageError, a std::runtime_error (a missing file), a wrong-type argument.
;;; Scheme -> C++ -> Scheme: a Scheme procedure called from C++ that throws or raises: the
;;; read-controller #:inputs resolver, and the progress procedure %evaluate calls between
;;; chunks of simulations (with the evaluator's vectors and worker results alive in C++).
;;; Escapes: the same callbacks leaving by an escape continuation (call/ec) or abort-to-prompt,
;;; which the boundary stops and turns into an evomotion-usage-error (scheme/boundary.hpp), so
;;; the C++ frames in between unwind; before, each escape leaked about 16 KB.
;;; Scheme through evolve: a fitness lambda that raises, inside a whole (tiny) evolve.
(use-modules (srfi srfi-64) (evomotion) (harness) (ice-9 control)
             ((evomotion primitives) #:select (%make-evaluator %evaluate)))

(define count (string->number (or (getenv "EVO_LEAK_COUNT") "1000")))

(define (times thunk)
  "Call THUNK COUNT times; the number of calls that returned true."
  (let loop ((i 0) (hits 0))
    (if (= i count) hits (loop (+ i 1) (if (thunk i) (+ hits 1) hits)))))

(define (raises? key thunk)
  "True when THUNK throws KEY."
  (catch key (lambda () (thunk) #f) (lambda _ #t)))

(define bad-gp (temp-file "bad.gp"))
(call-with-output-file bad-gp
  (lambda (port) (display "(evomotion-controller 1)\n(creature sims)\n(dof hip (+ 1 (nope 2)))\n" port)))
(define walker-file (data-file "sims-walker.gp"))

(test-begin "leak-boundary")

(test-group "C++ errors into Scheme"
  (test-equal "unknown operators in genome text" count
    (times (lambda (i) (raises? 'evomotion-parse-error
                                (lambda () (string->genome (format #f "(+ ~a (nope~a 2))" i i)))))))
  (test-equal "a bad .gp file" count
    (times (lambda (i) (equal? bad-gp (parse-error-file (condition-of (lambda () (read-controller bad-gp))))))))
  (test-equal "a missing file" count
    (times (lambda (i) (evomotion-error? (condition-of (lambda () (read-controller (format #f "/nonexistent/~a.gp" i))))))))
  (test-equal "usage errors" count
    (times (lambda (i) (raises? 'evomotion-usage-error (lambda () (operator-set '(nope)))))))
  (test-equal "wrong argument types" count
    (times (lambda (i) (raises? 'wrong-type-arg (lambda () (genome-size i)))))))

(test-group "Scheme errors through C++"
  (test-equal "a throwing #:inputs resolver" count
    (times (lambda (i) (raises? 'leak-test (lambda () (read-controller walker-file
                                                                       #:inputs (lambda (creature) (throw 'leak-test i))))))))
  (test-equal "a raising #:inputs resolver" count
    (times (lambda (i) (equal? (list 'boom i)
                               (with-exception-handler (lambda (e) e)
                                 (lambda () (read-controller walker-file #:inputs (lambda (creature) (raise-exception (list 'boom i)))))
                                 #:unwind? #t)))))
  (test-equal "an #:inputs resolver escaping by call/ec: a usage error, not an escape" count
    (times (lambda (i)
             (let ((c (call/ec (lambda (k)
                                 (condition-of (lambda () (read-controller walker-file #:inputs (lambda (creature) (k 'escaped)))))))))
               (and (pair? c) (eq? (car c) 'evomotion-usage-error)
                    (string-contains (evomotion-error-message c) "non-local exit"))))))
  (test-equal "an #:inputs resolver aborting to a prompt: a usage error" count
    (times (lambda (i)
             (let ((c (call-with-prompt 'leak-tag
                        (lambda () (condition-of (lambda () (read-controller walker-file
                                                                             #:inputs (lambda (creature) (abort-to-prompt 'leak-tag i))))))
                        (lambda (k . args) 'escaped))))
               (and (pair? c) (eq? (car c) 'evomotion-usage-error))))))
  (let* ((task (task-with walk-task #:max-steps 5))
         (evaluator (%make-evaluator (task-def task) 1))
         (population (list->vector (map (lambda (s) (random-controller task #:seed s)) (iota 4)))))
    (test-equal "a throwing progress procedure of %evaluate" count
      ;; progress is called after each chunk of simulations, and the evaluator's cache answers
      ;; a controller it has seen without simulating: every call gets 4 new controllers.
      (times (lambda (i)
               (let ((fresh (list->vector (map (lambda (k) (random-controller task #:seed (+ 100 (* 4 i) k))) (iota 4)))))
                 (raises? 'leak-test (lambda () (%evaluate evaluator fresh (lambda (done total) (throw 'leak-test done)))))))))
    (test-equal "a progress procedure of %evaluate escaping by call/ec: a usage error" count
      (times (lambda (i)
               (let ((fresh (list->vector (map (lambda (k) (random-controller task #:seed (+ 100000 (* 4 i) k))) (iota 4)))))
                 (let ((c (call/ec (lambda (k) (condition-of (lambda () (%evaluate evaluator fresh (lambda (done total) (k 'escaped)))))))))
                   (and (pair? c) (eq? (car c) 'evomotion-usage-error)))))))
    (test-assert "the evaluator still works afterwards" (vector? (%evaluate evaluator population #f)))))

(test-group "a raising fitness lambda inside evolve"
  (let ((task (task-with walk-task #:max-steps 5 #:fitness (lambda (run phase) (error "fitness boom")))))
    (test-equal (quotient count 10)
      (let loop ((i 0) (hits 0))
        (if (= i (quotient count 10))
            hits
            (loop (+ i 1)
                  (let ((c (condition-of (lambda () (evolve task #:pop 2 #:generations 1 #:seed i
                                                             #:threads 1 #:progress #f)))))
                    ;; (evomotion-error "evolve" FMT ARGS (fitness-error GENERATION INDEX KEY ARGS))
                    (if (and (evomotion-error? c) (eq? 'fitness-error (car (list-ref c 4)))) (+ hits 1) hits))))))))

(test-equal "still working afterwards" "(+ 1 2)" (genome->string (string->genome "(+ 1 2)")))
;; Collect what the cases left unreachable, so that the finalizers of their C++ objects (the
;; evaluators of the evolve runs, with their worker threads) run before the leak check looks.
(gc) (gc) (gc)
(test-exit "leak-boundary")
