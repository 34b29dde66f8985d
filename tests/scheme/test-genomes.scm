;;; Genomes: reading, printing, measuring, evaluating, simplifying, hashing, random
;;; generation and variation, through the (evomotion) module.
(use-modules (srfi srfi-64) (evomotion) (harness))

(test-begin "genomes")

(define xy (operator-set '(+ - * / abs iflz > <) #:inputs '(x (pos y root))))

(test-group "read and print"
  (test-equal "(+ 1 2)" (genome->string (string->genome "(+ 1 2)")))
  (test-equal "canonical spacing and numbers" "(* (abs (pos y root)) 0.25)"
    (genome->string (string->genome "(*   (abs (pos y root))\n .25)" xy)))
  (test-assert (genome? (string->genome "x" xy)))
  (test-assert (not (genome? 42)))
  (test-equal "default set has the Sims inputs" "(+ time (pos x root))"
    (genome->string (string->genome "(+ time (pos x root))")))
  (test-assert "genome keeps its operator set"
    (operator-set=? xy (genome-operators (string->genome "x" xy))))
  (test-assert "printer shows the text"
    (string-contains (call-with-output-string (lambda (p) (write (string->genome "(+ x 1)" xy) p)))
                     "#<genome (+ x 1)>")))

(test-group "size and depth"
  (let ((g (string->genome "(+ (* x 2) (abs (pos y root)))" xy)))
    (test-equal 6 (genome-size g))
    (test-equal 3 (genome-depth g)))
  (test-equal 1 (genome-depth (string->genome "3" xy))))

(test-group "eval"
  (let ((g (string->genome "(+ (* x 2) (abs (pos y root)))" xy)))
    (test-equal 7.0 (genome-eval g '(2 -3)))
    (test-equal "vector inputs" 7.0 (genome-eval g #(2 -3))))
  (test-equal "protected division" 1.0 (genome-eval (string->genome "(/ x 0)" xy) '(5 0)))
  (test-equal "iflz" -1.0 (genome-eval (string->genome "(iflz x -1 1)" xy) '(-0.5 0)))
  (test-equal "no inputs needed for a constant set" 3.0
    (genome-eval (string->genome "(+ 1 2)" (operator-set '(+)))))
  (test-equal "wrong input count is a usage error" 'evomotion-usage-error
    (car (condition-of (lambda () (genome-eval (string->genome "x" xy) '(1))))))
  (test-equal "without INPUTS every input is 0 (the default operator set's 22)" 3.0
    (genome-eval (string->genome "(+ 1 2)")))
  (test-equal "without INPUTS, an input reads 0" 1.0 (genome-eval (string->genome "(+ time 1)")))
  (let ((g (string->genome "(+ (* x 2) (abs (pos y root)))" xy)))
    (test-equal "inputs by name" 7.0 (genome-eval g '((x . 2) ((pos y root) . -3))))
    (test-equal "by name, in any order, the others 0" 3.0 (genome-eval g '(((pos y root) . -3))))
    (test-equal "a name as a string" 4.0 (genome-eval g '(("x" . 2))))
    (test-raises "an unknown name" 'evomotion-usage-error (genome-eval g '((time . 1))))
    (test-raises "a name twice" 'evomotion-usage-error (genome-eval g '((x . 1) (x . 2))))
    (test-raises "a value that is not a number" 'evomotion-usage-error (genome-eval g '((x . "2"))))))

(test-group "eval-rows"
  (let ((g (string->genome "(+ (* x 2) (/ (pos y root) x))" xy))
        (rows '((2 -3) (0 5) (-1.5 0.25) (1e300 -1e300))))
    (test-equal "one value per row, each genome-eval's"
      (map (lambda (r) (genome-eval g r)) rows) (f64vector->list (genome-eval-rows g rows)))
    (test-equal "vector of vectors" (genome-eval-rows g rows)
      (genome-eval-rows g (list->vector (map list->vector rows))))
    (test-equal "no rows" 0 (f64vector-length (genome-eval-rows g '()))))
  (test-equal "a row of the wrong length is a usage error" 'evomotion-usage-error
    (car (condition-of (lambda () (genome-eval-rows (string->genome "x" xy) '((1 2) (1)))))))
  (test-equal "a row that is not numbers is a wrong-type-arg" 'wrong-type-arg
    (car (condition-of (lambda () (genome-eval-rows (string->genome "x" xy) '((1 a))))))))

(test-group "fitness cases"
  (let* ((g (string->genome "(+ (* x 2) (/ (pos y root) x))" xy))
         (rows '((2 -3) (0 5) (-1.5 0.25) (1e300 -1e300)))
         (cases (make-fitness-cases rows))
         (vcases (make-fitness-cases (list->vector (map list->vector rows)) #:targets #(1 2 3 4))))
    (test-assert (fitness-cases? cases))
    (test-assert "a list of rows is not fitness cases" (not (fitness-cases? rows)))
    (test-equal 4 (fitness-cases-count cases))
    (test-equal "genome-eval-rows on fitness cases: the same f64vector as on the rows"
      (genome-eval-rows g rows) (genome-eval-rows g cases))
    (test-equal "vector rows and targets" (genome-eval-rows g rows) (genome-eval-rows g vcases))
    (test-equal "rows of the wrong width for the genome are a usage error" 'evomotion-usage-error
      (car (condition-of (lambda () (genome-eval-rows (string->genome "x" xy)
                                                      (make-fitness-cases '((1 2 3))))))))
    (test-equal "rows of different lengths are a usage error" 'evomotion-usage-error
      (car (condition-of (lambda () (make-fitness-cases '((1 2) (1)))))))
    (test-equal "no rows is a usage error" 'evomotion-usage-error
      (car (condition-of (lambda () (make-fitness-cases '())))))
    (test-equal "one target per row" 'evomotion-usage-error
      (car (condition-of (lambda () (make-fitness-cases rows #:targets '(1 2))))))
    (test-equal "targets must be numbers" 'wrong-type-arg
      (car (condition-of (lambda () (make-fitness-cases rows #:targets '(1 2 3 x))))))
    (test-equal "rows must be numbers" 'wrong-type-arg
      (car (condition-of (lambda () (make-fitness-cases '((1 a)))))))))

(test-group "simplify"
  (let* ((g (string->genome "(+ (* x 1) (+ 2 3))" xy))
         (s (genome-simplify g)))
    (test-assert (< (genome-size s) (genome-size g)))
    (test-equal "same value" (genome-eval g '(1.5 0)) (genome-eval s '(1.5 0)))
    (test-assert "intron share in (0, 1)"
      (let ((share (genome-intron-share g))) (and (> share 0) (< share 1))))
    (test-equal "nothing to simplify" 0.0 (genome-intron-share (string->genome "(+ x (pos y root))" xy)))))

(test-group "hash and equality"
  (let ((a (string->genome "(+ x 1)" xy))
        (b (string->genome "(+  x  1.0)" xy))
        (c (string->genome "(+ x 2)" xy)))
    (test-assert (genome=? a b))
    (test-assert (not (genome=? a c)))
    (test-equal (genome-hash a) (genome-hash b))
    (test-assert (not (= (genome-hash a) (genome-hash c))))
    (test-assert (exact-integer? (genome-hash a)))))

(test-group "random genomes"
  (let ((a (random-genome xy #:seed 7 #:method 'full #:limit-type 'depth #:limit 4))
        (b (random-genome xy #:seed 7 #:method 'full #:limit-type 'depth #:limit 4)))
    (test-assert "same seed, same genome" (genome=? a b))
    (test-equal "full reaches the depth" 4 (genome-depth a)))
  (test-assert "different seeds differ"
    (not (equal? (map (lambda (s) (genome->string (random-genome xy #:seed s #:limit 5))) '(1 2 3 4))
                 (map (lambda (s) (genome->string (random-genome xy #:seed 1 #:limit 5))) '(1 2 3 4)))))
  (test-assert "size limit respected"
    (and-map (lambda (s) (<= (genome-size (random-genome xy #:seed s #:method 'grow #:limit-type 'size #:limit 9)) 9))
             (iota 50)))
  (test-assert "ramped depth limit respected"
    (and-map (lambda (s) (<= (genome-depth (random-genome xy #:seed s #:method 'ramped #:limit 5)) 5))
             (iota 50)))
  (test-equal "bad method" 'evomotion-usage-error
    (car (condition-of (lambda () (random-genome xy #:method 'bushy)))))
  (let ((c (condition-of (lambda () (random-genome xy #:method 'bushy)))))
    (test-equal "a bad method names random-genome" "random-genome" (cadr c))
    (test-assert "and the methods" (string-contains (apply format #f (caddr c) (cadddr c)) "grow, full or ramped, not bushy"))))

(test-group "variation"
  (let ((a (string->genome "(+ (* x 2) (abs (pos y root)))" xy))
        (b (string->genome "(- (/ x 3) (iflz x 1 -1))" xy)))
    (call-with-values (lambda () (genome-crossover a b #:seed 3))
      (lambda (c d)
        (test-assert (and (genome? c) (genome? d)))
        (test-equal "crossover conserves nodes" (+ (genome-size a) (genome-size b))
          (+ (genome-size c) (genome-size d)))
        (test-assert "deterministic"
          (call-with-values (lambda () (genome-crossover a b #:seed 3))
            (lambda (c2 d2) (and (genome=? c c2) (genome=? d d2)))))))
    (let ((m (genome-mutate a #:seed 11 #:kind 'point)))
      (test-equal "point mutation keeps the size" (genome-size a) (genome-size m))
      (test-assert "point mutation changes something"
        (not (and-map (lambda (s) (genome=? a (genome-mutate a #:seed s #:kind 'point))) (iota 5)))))
    (test-assert "subtree mutation gives a genome"
      (genome? (genome-mutate a #:seed 2 #:kind 'subtree #:max-subtree 5)))
    (let ((c (condition-of (lambda () (genome-mutate a #:kind 'swap)))))
      (test-equal "a bad kind is a usage error of genome-mutate" '(evomotion-usage-error "genome-mutate")
        (list (car c) (cadr c)))
      (test-assert "naming the kinds" (string-contains (apply format #f (caddr c) (cadddr c)) "point or subtree, not swap")))
    (test-equal "different input names cannot cross" 'evomotion-usage-error
      (car (condition-of (lambda () (genome-crossover a (string->genome "time") #:seed 1)))))))

(test-exit "genomes")
