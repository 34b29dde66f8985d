;;; The C++/Scheme boundary: C++ errors as Scheme conditions, wrong types, and many errors
;;; through the boundary in both directions.
(use-modules (srfi srfi-64) (srfi srfi-34) (evomotion) (harness))

(test-begin "errors")

(test-group "bad genome text"
  (let ((c (condition-of (lambda () (string->genome "(+ 1\n  (foo 2))")))))
    (test-equal 'evomotion-parse-error (car c))
    (test-assert (evomotion-parse-error? c))
    (test-assert (evomotion-error? c))
    (test-equal 2 (parse-error-line c))
    (test-equal 4 (parse-error-column c))
    (test-equal "genome" (parse-error-file c))
    (test-assert (string-prefix? "unknown operator foo" (parse-error-what c)))
    (test-assert "message has the location" (string-prefix? "genome:2:4: unknown operator foo" (evomotion-error-message c)))
    (test-assert "message lists the known operators" (string-contains (evomotion-error-message c) "iflz")))
  (test-equal "with guard, from the exception object: the unclosed paren" '(1 1)
    (guard (e ((evomotion-parse-error? e) (list (parse-error-line e) (parse-error-column e))))
      (string->genome "(+ 1")))
  (test-equal "unknown input" 'evomotion-parse-error
    (car (condition-of (lambda () (string->genome "(+ 1 elbow)")))))
  (test-equal "trailing data" 'evomotion-parse-error
    (car (condition-of (lambda () (string->genome "(+ 1 2) 3"))))))

(test-group "readable messages"
  (let* ((c (condition-of (lambda () (string->genome "(+ 1 (foo 2))"))))
         (text (call-with-output-string (lambda (port) (print-exception port #f (car c) (cdr c))))))
    (test-assert text (string-prefix? "In procedure string->genome: genome:1:7: unknown operator foo" text))
    (test-equal "condition-text of (KEY . ARGS) is the printed text, one line" (string-trim-right text)
      (condition-text c))
    (test-equal "condition-text of the exception object is the same" (string-trim-right text)
      (guard (e (#t (condition-text e))) (string->genome "(+ 1 (foo 2))")))
    (test-equal "condition-text writes anything else" "(1 \"a\")" (condition-text '(1 "a")))))

(test-group "wrong argument types"
  (define (key-of thunk) (car (or (condition-of thunk) '(none))))
  (define g (string->genome "(+ 1 2)"))
  (test-equal 'wrong-type-arg (key-of (lambda () (genome-size 5))))
  (test-equal 'wrong-type-arg (key-of (lambda () (genome->string "(+ 1 2)"))))
  (test-equal 'wrong-type-arg (key-of (lambda () (string->genome 'x))))
  (test-equal 'wrong-type-arg (key-of (lambda () (string->genome "1" 'not-a-set))))
  (test-equal 'wrong-type-arg (key-of (lambda () (genome-eval g '(a b)))))
  (test-equal 'wrong-type-arg (key-of (lambda () (genome-eval g 7))))
  (test-equal 'wrong-type-arg (key-of (lambda () (random-genome thesis-operators #:seed -1))))
  (test-equal 'wrong-type-arg (key-of (lambda () (random-genome thesis-operators #:limit 'big))))
  (test-equal 'wrong-type-arg (key-of (lambda () (genome-crossover g 'b))))
  (test-equal 'wrong-type-arg (key-of (lambda () (controller-genome g 'hip))))
  (test-equal 'wrong-type-arg (key-of (lambda () (make-controller '((hip . 3))))))
  (test-equal 'wrong-type-arg (key-of (lambda () (read-controller 42))))
  (test-equal 'wrong-type-arg (key-of (lambda () (read-controller "x.gp" #:inputs 42))))
  (test-equal "the public name in the message" "genome-size"
    (cadr (condition-of (lambda () (genome-size 5))))))

(test-group "C++ errors into Scheme, 1000 times"
  (test-equal 1000
    (let loop ((i 0) (caught 0))
      (if (= i 1000)
          caught
          (loop (+ i 1)
                (+ caught
                   (catch 'evomotion-parse-error
                     (lambda () (string->genome (string-append "(+ 1 (bad" (number->string i) " 2))")) 0)
                     (lambda (key . args) (if (= (parse-error-column (cons key args)) 7) 1 0))))))))
  (test-equal "usage errors too" 1000
    (let loop ((i 0) (caught 0))
      (if (= i 1000)
          caught
          (loop (+ i 1) (+ caught (if (evomotion-usage-error? (condition-of (lambda () (operator-set '(nope))))) 1 0))))))
  (test-equal "still working afterwards" "(+ 1 2)" (genome->string (string->genome "(+ 1 2)"))))

(define walker-file (data-file "sims-walker.gp"))

(test-group "Scheme errors through C++, 1000 times"
  (test-equal "a throw from a callback arrives unchanged" 1000
    (let loop ((i 0) (caught 0))
      (if (= i 1000)
          caught
          (loop (+ i 1)
                (+ caught
                   (catch 'my-error
                     (lambda () (read-controller walker-file #:inputs (lambda (creature) (throw 'my-error i creature))) 0)
                     (lambda (key n creature) (if (and (= n i) (eq? creature 'sims)) 1 0))))))))
  (test-equal "a raised object arrives unchanged" '(boom 7)
    (with-exception-handler
     (lambda (e) e)
     (lambda () (read-controller walker-file #:inputs (lambda (creature) (raise-exception '(boom 7)))))
     #:unwind? #t))
  (test-equal "an evomotion error inside a callback keeps its data" 9
    (parse-error-column
     (condition-of (lambda () (read-controller walker-file
                                               #:inputs (lambda (creature) (string->genome "(+ 1 2) (foo")))))))
  (test-equal "a callback returning junk is a usage error" 'evomotion-usage-error
    (car (condition-of (lambda () (read-controller walker-file #:inputs (lambda (creature) 42))))))
  (gc)
  (test-assert "still working afterwards" (controller? (read-controller walker-file))))

(test-exit "errors")
