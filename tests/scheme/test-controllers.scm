;;; Controllers and .gp files.
(use-modules (srfi srfi-64) (ice-9 textual-ports) (evomotion) (harness))

(test-begin "controllers")

(define walker-file (data-file "sims-walker.gp"))
(define walker (read-controller walker-file))

(test-group "read"
  (test-assert (controller? walker))
  (test-equal '(left-shoulder-z left-shoulder-y left-elbow right-shoulder-z right-shoulder-y right-elbow)
    (controller-dofs walker))
  (test-equal 'sims (controller-creature walker))
  (test-equal "(* (abs (pos y root)) 0.25)" (genome->string (controller-genome walker 'left-shoulder-y)))
  (test-equal 3.21 (assq-ref (controller-meta walker) 'fitness))
  (test-equal '(12 40) (assq-ref (controller-meta walker) 'parents))
  (test-equal "genome evaluates with the creature's inputs" 2.0
    (let* ((g (controller-genome walker 'right-shoulder-y))
           (names (operator-set-inputs (genome-operators g))))
      ;; (+ (> (pos x root) 0) (< (pos z root) -1)) with x = 0.2 and z = -2
      (genome-eval g (map (lambda (n) (cond ((equal? n '(pos x root)) 0.2)
                                            ((equal? n '(pos z root)) -2)
                                            (else 0)))
                          names))))
  (test-assert "matches its canonical rewrite"
    (controller=? walker (read-controller (data-file "sims-walker.canonical.gp")))))

(test-group "write and read back"
  (let ((file (temp-file "walker.gp")))
    (write-controller walker file #:meta '((fitness . 4.5) (generation . 7) (note . 1/4)))
    (let ((back (read-controller file)))
      (test-assert (controller=? walker back))
      (test-equal (controller-hash walker) (controller-hash back))
      (test-equal 4.5 (assq-ref (controller-meta back) 'fitness))
      (test-equal 7 (assq-ref (controller-meta back) 'generation))
      (test-equal 0.25 (assq-ref (controller-meta back) 'note))
      (test-equal "other entries kept" '(12 40) (assq-ref (controller-meta back) 'parents))
      (test-equal "text is canonical" (controller->string back) (call-with-input-file file get-string-all))))
  (let ((file (temp-file "strings.gp")))
    (write-controller walker file #:meta '((name . "a; (b) \"c\"") (v . #(1 2.5 x)) (flag . #t)))
    (let ((meta (controller-meta (read-controller file))))
      (test-equal "a string reads back" "a; (b) \"c\"" (assq-ref meta 'name))
      (test-equal "a vector reads back" #(1 2.5 x) (assq-ref meta 'v))
      (test-equal "a boolean reads back" #t (assq-ref meta 'flag))))
  (test-equal "unwritable meta value: not finite" 'evomotion-usage-error
    (car (condition-of (lambda () (write-controller walker (temp-file "x.gp") #:meta `((name . ,(/ 1. 0.))))))))
  (test-equal "unwritable meta value: a symbol that does not read back" 'evomotion-usage-error
    (car (condition-of (lambda () (write-controller walker (temp-file "x.gp") #:meta `((name . ,(string->symbol "a b"))))))))
  (test-equal "unwritable directory" 'evomotion-error
    (car (condition-of (lambda () (write-controller walker "/nonexistent-dir/x.gp"))))))

(test-group "make and set"
  (let* ((a (string->genome "(+ time 1)"))
         (b (string->genome "(abs (pos x root))"))
         (c (make-controller `((hip . ,a) (knee . ,b)) #:creature 'expression #:meta '((seed . 3)))))
    (test-equal '(hip knee) (controller-dofs c))
    (test-assert (genome=? b (controller-genome c 'knee)))
    (test-equal '((seed . 3)) (controller-meta c))
    (let ((d (controller-set-genome c 'knee a)))
      (test-assert "new controller" (genome=? a (controller-genome d 'knee)))
      (test-assert "old one unchanged" (genome=? b (controller-genome c 'knee)))
      (test-assert (not (= (controller-hash c) (controller-hash d)))))
    (test-equal "unknown DOF" 'evomotion-usage-error
      (car (condition-of (lambda () (controller-genome c 'elbow)))))
    (test-equal "genome over other inputs" 'evomotion-usage-error
      (car (condition-of (lambda () (controller-set-genome c 'hip (string->genome "x" (operator-set '(+) #:inputs '(x)))))))))
  (test-equal "duplicate DOF" 'evomotion-usage-error
    (car (condition-of (lambda () (make-controller `((a . ,(string->genome "1")) (a . ,(string->genome "2")))))))))

(test-group "eval-rows"
  (let* ((ops (operator-set '(+ - * /) #:inputs '(x y)))
         (f (string->genome "(+ (* x 2) (/ y x))" ops))
         (g (string->genome "(- (* x x) (* y 3))" ops))
         (c (make-controller `((f . ,f) (g . ,g)) #:creature 'expression))
         (rows '((2 -3) (0 5) (-1.5 0.25) (1e300 -1e300))))
    (test-equal "bit for bit genome-eval-rows of controller-genome, per DOF"
      (list (genome-eval-rows f rows) (genome-eval-rows g rows))
      (list (controller-eval-rows c 'f rows) (controller-eval-rows c 'g rows)))
    (test-equal "vector of vectors" (controller-eval-rows c 'g rows)
      (controller-eval-rows c 'g (list->vector (map list->vector rows))))
    (test-equal "no rows" 0 (f64vector-length (controller-eval-rows c 'f '())))
    (test-equal "unknown DOF" 'evomotion-usage-error
      (car (condition-of (lambda () (controller-eval-rows c 'h rows)))))
    (test-equal "a row of the wrong length is a usage error" 'evomotion-usage-error
      (car (condition-of (lambda () (controller-eval-rows c 'f '((1 2) (1)))))))
    (test-equal "a row that is not numbers is a wrong-type-arg" 'wrong-type-arg
      (car (condition-of (lambda () (controller-eval-rows c 'f '((1 a)))))))
    (test-equal "not a controller" 'wrong-type-arg
      (car (condition-of (lambda () (controller-eval-rows f 'f rows)))))))

;; controller-abs-error against the Scheme loop it replaces (bench/quartic.scm's former
;; fitness): the same sum bit for bit (eqv?) and the same hit count, over random genomes.
(test-group "controller-abs-error"
  (let* ((task (make-expression-task #:inputs '(x) #:dofs '(f) #:operators '(+ - * /) #:constant-share 0.3
                                     #:fitness (lambda (c phase) 0)))
         (ops (task-operators task))
         (points (map (lambda (i) (- (* 2.0 (/ i 19)) 1)) (iota 20)))
         (targets (map (lambda (x) (+ (* x x x x) (* x x x) (* x x) x)) points))
         (cases (make-fitness-cases (map list points) #:targets targets))
         (pop ((@ (evomotion primitives) %random-controllers) 11 0 200 '(f) ops 'expression '()))
         (by-loop (lambda (c hit)
                    (let ((vs (controller-eval-rows c 'f (map list points))))
                      (let loop ((i 0) (ts targets) (sum 0.0) (hits 0))
                        (if (null? ts)
                            (list sum hits)
                            (let ((e (abs (- (f64vector-ref vs i) (car ts)))))
                              (loop (+ i 1) (cdr ts) (+ sum e) (if (<= e hit) (+ hits 1) hits))))))))
         (by-primitive (lambda (c hit)
                         (call-with-values (lambda () (controller-abs-error c 'f cases #:hit hit)) list)))
         (mismatches (lambda (hit)
                       (let loop ((i 0) (bad 0))
                         (if (= i (vector-length pop))
                             bad
                             (let ((c (vector-ref pop i)))
                               (loop (+ i 1) (if (equal? (by-loop c hit) (by-primitive c hit)) bad (+ bad 1)))))))))
    (test-equal "the Scheme loop's sum and hits for 200 random controllers, hit 0.01" 0 (mismatches 0.01))
    (test-equal "the same with hit 0.5" 0 (mismatches 0.5))
    (test-assert "some controllers hit some but not all points at 0.5"
      (let loop ((i 0))
        (and (< i (vector-length pop))
             (let ((h (cadr (by-primitive (vector-ref pop i) 0.5))))
               (or (< 0 h 20) (loop (+ i 1)))))))
    (let ((exact (make-controller (list (cons 'f (string->genome "(+ (+ (+ (* (* (* x x) x) x) (* (* x x) x)) (* x x)) x)" ops)))
                                  #:creature 'expression)))
      (test-equal "the quartic in the targets' own order of operations: error 0, 20 hits" '(0.0 20) (by-primitive exact 0)))
    (test-equal "without targets: a usage error" 'evomotion-usage-error
      (car (condition-of (lambda () (controller-abs-error (vector-ref pop 0) 'f (make-fitness-cases '((1))))))))
    (test-equal "unknown DOF" 'evomotion-usage-error
      (car (condition-of (lambda () (controller-abs-error (vector-ref pop 0) 'g cases)))))
    (test-equal "rows, not fitness cases: a wrong-type-arg" 'wrong-type-arg
      (car (condition-of (lambda () (controller-abs-error (vector-ref pop 0) 'f (map list points))))))
    (test-equal "fitness cases in controller-eval-rows: the same values as the rows"
      (controller-eval-rows (vector-ref pop 3) 'f (map list points))
      (controller-eval-rows (vector-ref pop 3) 'f cases))))

(test-group "controllers-distinct-count"
  (let* ((ops (task-operators (make-expression-task #:inputs '(x) #:dofs '(f) #:fitness (lambda (c p) 0))))
         (pop ((@ (evomotion primitives) %random-controllers) 4 0 60 '(f) ops 'expression '()))
         (with-copies (list->vector (append (vector->list pop) (vector->list pop)
                                            (list (vector-ref pop 0)))))
         (by-table (lambda (v)
                     (let ((seen (make-hash-table)))
                       (for-each (lambda (c) (hashv-set! seen (controller-hash c) #t)) (vector->list v))
                       (hash-count (const #t) seen)))))
    (test-equal "the hash-table count" (by-table pop) (controllers-distinct-count pop))
    (test-equal "copies count once" (by-table pop) (controllers-distinct-count with-copies))
    (test-assert "random controllers are mostly distinct" (> (controllers-distinct-count pop) 30))
    (test-equal 0 (controllers-distinct-count #()))
    (test-equal "not controllers: a wrong-type-arg" 'wrong-type-arg
      (car (condition-of (lambda () (controllers-distinct-count (vector (vector-ref pop 0) 1))))))))

(test-group "input resolvers"
  (test-equal "a list" '(time)
    (let ((file (temp-file "tiny.gp")))
      (call-with-output-file file
        (lambda (p) (display "(controller (creature robot) (operators + -) (dof a (+ time 1)))" p)))
      (operator-set-inputs (controller-operators (read-controller file #:inputs '(time))))))
  (test-equal "a procedure, given the creature name" '(robot)
    (let ((file (temp-file "tiny.gp")) (seen '()))
      (call-with-output-file file
        (lambda (p) (display "(controller (creature robot) (operators + -) (dof a (+ time 1)))" p)))
      (read-controller file #:inputs (lambda (creature) (set! seen (cons creature seen)) '(time)))
      seen))
  (test-equal "unknown creature in the registry" 'evomotion-parse-error
    (let ((file (temp-file "tiny.gp")))
      (call-with-output-file file
        (lambda (p) (display "(controller (creature robot) (operators + -) (dof a (+ time 1)))" p)))
      (car (condition-of (lambda () (read-controller file)))))))

(test-group "bad files"
  (let* ((file (temp-file "bad.gp"))
         (_ (call-with-output-file file
              (lambda (p) (display "(controller (creature sims)\n  (operators + -)\n  (dof a (* time 2)))" p))))
         (c (condition-of (lambda () (read-controller file)))))
    (test-equal 'evomotion-parse-error (car c))
    (test-equal file (parse-error-file c))
    (test-equal 3 (parse-error-line c))
    (test-equal "at the operator *" 11 (parse-error-column c))
    (test-assert (string-contains (parse-error-what c) "*")))
  ;; A controller written on one line whose (abs time) lacks its ")": the error is at the place
  ;; of the ")" (after abs's one argument), not at the (controller form.
  (let* ((file (temp-file "one-line.gp"))
         (text "(controller (creature sims) (operators + abs) (dof a (+ (abs time 1)) (dof b 2))")
         (_ (call-with-output-file file (lambda (p) (display text p))))
         (c (condition-of (lambda () (read-controller file #:inputs '(time))))))
    (test-equal 'evomotion-parse-error (car c))
    (test-equal file (parse-error-file c))
    (test-equal 1 (parse-error-line c))
    (test-equal "after abs's argument" (+ 1 (string-contains text " 1))")) (parse-error-column c))
    (test-assert "naming abs and its arity" (string-contains (parse-error-what c) "after the 1 argument of abs: abs takes 1")))
  (test-equal "a one-line genome: after sin's argument" '(1 21)
    (let ((c (condition-of (lambda () (string->genome "(+ (sin (pos x root) 0.5)")))))
      (list (parse-error-line c) (parse-error-column c))))
  (test-equal "missing file" 'evomotion-error
    (car (condition-of (lambda () (read-controller "/nonexistent/x.gp"))))))

;; A bred or random population is one store of controllers, each controller a view into it:
;; a controller kept after its population vector is dropped keeps the store alive.
(test-group "a population's controllers outlive its vector"
  (let* ((ops (task-operators (make-expression-task #:inputs '(x) #:dofs '(f) #:constant-share 0
                                                    #:fitness (lambda (c phase) 0))))
         (make-pop (lambda () ((@ (evomotion primitives) %random-controllers) 5 0 200 '(f) ops 'expression '())))
         (kept (vector-ref (make-pop) 123))
         (text (controller->string kept)))
    (do ((i 0 (+ i 1))) ((= i 5))
      (make-pop)
      (make-list 100000 i)
      (gc))
    (test-equal "its text is unchanged after collections" text (controller->string kept))
    (test-assert "it equals the same individual drawn again" (controller=? kept (vector-ref (make-pop) 123)))
    (test-equal (controller-hash (vector-ref (make-pop) 123)) (controller-hash kept))))

(test-group "controller-set-genome drops the stale fitness"
  (let* ((c (make-controller (map (lambda (d) (cons d (string->genome "0.5"))) (creature-dofs (sims-creature)))
                             #:meta '((fitness . 1.5) (generation . 7))))
         (edited (controller-set-genome c 'left-elbow (string->genome "(sin time)"))))
    (test-equal "the original keeps it" 1.5 (assq-ref (controller-meta c) 'fitness))
    (test-equal "the edited controller has no fitness, the rest is kept" '((generation . 7)) (controller-meta edited))))

(test-group "read-controller checks the DOFs of a known creature, with file and line"
  (let* ((text (call-with-input-file (data-file "sims-walker.gp") get-string-all))
         (write-gp (lambda (name text)
                     (let ((file (temp-file name)))
                       (call-with-output-file file (lambda (port) (display text port)))
                       file)))
         (replace (lambda (text old new)
                    (let ((at (string-contains text old)))
                      (string-append (substring text 0 at) new (substring text (+ at (string-length old)))))))
         (line-of (lambda (text part)
                    (+ 1 (string-count (substring text 0 (string-contains text part)) #\newline))))
         (misspelled (replace text "(dof left-elbow" "(dof left-elbo"))
         (c (condition-of (lambda () (read-controller (write-gp "misspelled.gp" misspelled))))))
    (test-assert "a misspelled DOF is a parse error" (evomotion-parse-error? c))
    (test-equal "at the DOF's line" (line-of misspelled "(dof left-elbo") (parse-error-line c))
    (test-assert "naming it and the creature's DOFs"
      (and (string-contains (parse-error-what c) "unknown DOF left-elbo")
           (string-contains (parse-error-what c) "left-shoulder-z left-shoulder-y left-elbow")))
    (let* ((start (string-contains text "(dof right-elbow"))
           (missing (string-append (substring text 0 start) ")"))
           (m (condition-of (lambda () (read-controller (write-gp "missing.gp" missing))))))
      (test-assert "a missing DOF is a parse error" (evomotion-parse-error? m))
      (test-assert "naming it" (string-contains (parse-error-what m) "missing (dof right-elbow ...)")))))

(test-group "DOFs are checked for any creature given, registered or not (a BVH figure)"
  (let* ((bvh (bvh->creature (data-file "thesis-sims.bvh") #:limits (data-file "thesis-sims.limits")
                             #:name 'dof-check-figure))
         (task (make-task #:creature bvh #:max-steps 20))
         (dof (symbol->string (cadr (creature-dofs bvh))))
         (replace (lambda (text old new)
                    (let ((at (string-contains text old)))
                      (string-append (substring text 0 at) new (substring text (+ at (string-length old)))))))
         ;; The file names a creature this process has not registered, as a file from
         ;; another session may.
         (text (replace (controller->string (random-controller task #:seed 3))
                        "(creature dof-check-figure)" "(creature figure-elsewhere)"))
         (good (temp-file "figure.gp"))
         (bad (temp-file "figure-misspelled.gp")))
    (call-with-output-file good (lambda (port) (display text port)))
    (call-with-output-file bad
      (lambda (port) (display (replace text (string-append "(dof " dof " ") (string-append "(dof " dof "x ")) port)))
    (test-equal "the good file reads with #:creature" (creature-dofs bvh)
      (controller-dofs (read-controller good #:creature bvh)))
    (let ((c (condition-of (lambda () (read-controller bad #:creature bvh)))))
      (test-assert "a misspelled DOF is a parse error" (evomotion-parse-error? c))
      (test-equal "on its line" (+ 1 (string-count (substring text 0 (string-contains text (string-append "(dof " dof " "))) #\newline))
        (parse-error-line c))
      (test-assert "naming it" (string-contains (parse-error-what c) (string-append "unknown DOF " dof "x"))))
    (test-assert "read with #:inputs (no DOFs to check), simulate names the unknown DOF"
      (let ((c (condition-of (lambda () (simulate (read-controller bad #:inputs (creature-inputs bvh)) task)))))
        (and (evomotion-error? c) (string-contains (evomotion-error-message c) (string-append "unknown DOF " dof "x")))))
    (test-equal "#:creature and #:inputs together are refused" 'evomotion-usage-error
      (car (condition-of (lambda () (read-controller good #:creature bvh #:inputs '())))))))

;; evolve attaches the best's metadata directly (controller-with-meta), not by printing the
;; controller and reading the text back: the result must be what that round trip gives.
(test-group "metadata attached directly equals the .gp round trip"
  (let ((with-meta (@ (evomotion metadata) controller-with-meta))
        (metas (list '((fitness . 4.5) (generation . 7))
                     '((fitness . 1e-7) (phase . -0.0) (seed . 18446744073709551615))
                     '((fitness . 123456789.125) (note . 1/3) (task . walk))
                     '((task-settings (friction 0.8) (gravity (vector 0 -9.81 0)) (trace (pos y root))))
                     '((task-settings (gravity #(0 -9.81 0)) (trace ("(pos y root)")) (constraints-fail #t)))
                     '((parents 1 2) (big . 1e300) (tiny . 5e-324))
                     '())))
    (for-each
     (lambda (meta)
       (let ((direct (with-meta "test" walker meta))
             (round-trip ((@ (evomotion primitives) %string->controller) (controller->string walker #:meta meta)
                                                                          (controller-operators walker) "test")))
         (test-equal (format #f "~s: the same .gp text" meta)
           (controller->string round-trip) (controller->string direct))
         (test-equal (format #f "~s: the same metadata" meta)
           (controller-meta round-trip) (controller-meta direct))
         (test-assert (format #f "~s: the same controller" meta) (controller=? round-trip direct))))
     metas)
    (test-equal "an unwritable value is refused as by the writer" 'evomotion-usage-error
      (car (condition-of (lambda () (with-meta "test" walker `((name . ,(string->symbol "a b"))))))))))

(test-exit "controllers")
