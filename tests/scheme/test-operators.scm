;;; Operator sets and creature inputs.
(use-modules (srfi srfi-64) (evomotion) (harness))

(test-begin "operators")

(let ((ops (operator-set '(+ - * / abs iflz > <) #:constants '(-2 3) #:inputs '(time (pos x root)))))
  (test-assert (operator-set? ops))
  (test-assert (not (operator-set? 'ops)))
  (test-equal '(+ - * / abs iflz > <) (operator-set-names ops))
  (test-equal '(time (pos x root)) (operator-set-inputs ops))
  (test-equal '(-2.0 3.0) (operator-set-constants ops))
  (test-assert (string-contains (call-with-output-string (lambda (p) (write ops p)))
                                "#<operator-set + - * / abs iflz > <, 2 inputs>")))

(test-group "thesis-operators"
  (test-equal "the six nodes of 4.0.4.1" '(+ - * / abs iflz) (operator-set-names thesis-operators))
  (test-equal thesis-operator-names (operator-set-names thesis-operators))
  (test-equal "appendix E's complete coded set adds > and <" '(+ - * / abs iflz > <) appendix-e-operator-names)
  (test-equal '(-5.0 5.0) (operator-set-constants thesis-operators))
  (test-equal (creature-inputs 'sims) (operator-set-inputs thesis-operators)))

(test-group "Sims inputs"
  (let ((in (creature-inputs 'sims)))
    (test-equal 22 (length in))
    (test-equal 'time (car in))
    (test-assert (member '(pos z right-forearm) in))
    (test-assert (member '(angle y left-elbow) in))
    (test-assert (member '(angle z right-shoulder) in))
    (test-assert (not (member '(angle z left-elbow) in))))
  ;; The Sims creature is built in, humanoid-walk-task registers DeepMimic's humanoid and
  ;; humanoid-track-walk-task and humanoid-track-run-task the humanoid with its walk and run
  ;; clips; stand-task's balance sensors are a task setting and register no creature of
  ;; their own.
  (test-equal '(humanoid3d humanoid3d+humanoid3d_run humanoid3d+humanoid3d_walk sims) (known-creatures))
  (test-equal 'evomotion-usage-error (car (condition-of (lambda () (creature-inputs 'octopus))))))

(test-group "unknown operator names"
  (let ((c (condition-of (lambda () (operator-set '(+ frobnicate))))))
    (test-equal 'evomotion-usage-error (car c))
    (test-assert "names the culprit" (string-contains (evomotion-error-message c) "frobnicate"))
    (test-assert "lists the known ones"
      (and-map (lambda (op) (string-contains (evomotion-error-message c) (symbol->string op)))
               (known-operators)))))

(test-group "bad arguments"
  (test-equal 'wrong-type-arg (car (condition-of (lambda () (operator-set 5)))))
  (test-equal 'wrong-type-arg (car (condition-of (lambda () (operator-set '(+ 5))))))
  (test-equal 'wrong-type-arg (car (condition-of (lambda () (operator-set '(+) #:constants '(a b))))))
  (test-equal 'evomotion-usage-error (car (condition-of (lambda () (operator-set '(+) #:constants '(3 1))))))
  (test-equal 'evomotion-usage-error (car (condition-of (lambda () (operator-set '(+) #:inputs '(x x)))))))

(test-exit "operators")
