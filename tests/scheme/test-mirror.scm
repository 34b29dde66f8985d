;;; Left-right mirror symmetry ((evomotion mirror), evolve #:mirror; docs/evolution.md "Mirror
;;; symmetry"): the rewriting rules on posed genomes, SIMBICON (written symmetric by hand) walks
;;; the same mirrored, idempotence, evolve's populations mirror-symmetric and deterministic,
;;; and clear errors.
(use-modules (srfi srfi-64) (srfi srfi-1) (ice-9 textual-ports) (evomotion) (harness))

(test-begin "mirror")

(define gallery
  ;; tests/data -> the source tree's examples/gallery
  (string-append (dirname (dirname (or (getenv "EVO_TEST_DATA") "tests/data"))) "/examples/gallery"))

(define (quiet thunk)
  (let ((value #f))
    (with-output-to-string (lambda () (set! value (thunk))))
    value))

(define (message-of thunk) (format #f "~s" (condition-of thunk)))

(define simbicon (read-controller (string-append gallery "/simbicon.gp")))
(define short-walk (task-with humanoid-walk-task #:max-steps 1000))  ; 2 s

(define (text c dof) (genome->string (controller-genome c dof)))

(define (with-genomes c alist)
  "C with the genome texts of ALIST ((DOF . TEXT) ...) set."
  (fold (lambda (entry c)
          (controller-set-genome c (car entry) (string->genome (cdr entry) (controller-operators c))))
        c alist))

(test-group "the rewriting rules"
  (let* ((c (with-genomes simbicon
                          '((right_hip-x . "(+ (pitch right_hip) (* (com-stance z) (com-stance-vel z)))")
                            (right_hip-z . "(+ (com-stance x) (roll right_hip))")
                            (right_hip-y . "(- (yaw root) (pos x root))")
                            (right_knee-x . "(iflz (stance) -1.5 (angle y left_ankle))")
                            (right_ankle-x . "(* (pos z right_ankle) (state-time))")
                            (chest-x . "(pos x left_hip)"))))
         (m (mirror-controller c)))
    (test-equal "an X DOF keeps its sign; pitch, com-stance z and its velocity keep theirs"
      "(+ (pitch left_hip) (* (com-stance z) (com-stance-vel z)))" (text m 'left_hip-x))
    (test-equal "a Z DOF is negated; com-stance x and roll flip, read on the twin"
      "(- 0 (+ (- 0 (com-stance x)) (- 0 (roll left_hip))))" (text m 'left_hip-z))
    (test-equal "a Y DOF is negated; yaw and pos x flip"
      "(- 0 (- (- 0 (yaw root)) (- 0 (pos x root))))" (text m 'left_hip-y))
    (test-equal "the stance flips, a constant stays, angle y flips on the twin body"
      "(iflz (- 0 (stance)) -1.5 (- 0 (angle y right_ankle)))" (text m 'left_knee-x))
    (test-equal "pos z and the state time keep their sign"
      "(* (pos z left_ankle) (state-time))" (text m 'left_ankle-x))
    (test-equal "the right side is kept" (text c 'right_hip-z) (text m 'right_hip-z))
    (test-equal "a DOF of neither side is kept" "(pos x left_hip)" (text m 'chest-x))
    (test-assert "mirroring twice gives the same controller" (controller=? m (mirror-controller m)))))

(test-group "SIMBICON, symmetric by hand, walks the same mirrored"
  (let ((m (mirror-controller simbicon)))
    (test-assert "some left genomes are written differently"
      (not (string=? (text simbicon 'left_hip-x) (text m 'left_hip-x))))
    (test-equal "the same trajectory (hash) over 2 s"
      (run-trajectory-hash (simulate simbicon short-walk))
      (run-trajectory-hash (simulate m short-walk)))))

(define tiny (task-with humanoid-walk-task #:max-steps 60))

(define* (mirror-run #:key (threads 1) (seed 3))
  (quiet (lambda () (evolve tiny #:pop 12 #:generations 3 #:seed seed #:threads threads #:mirror #t
                            #:crossover-dofs 2 #:tournament 3))))

(test-group "evolve #:mirror"
  (let ((a (mirror-run #:threads 1)) (b (mirror-run #:threads 2)))
    (test-assert "every individual of the last generation is its own mirror image"
      (every (lambda (c) (controller=? c (mirror-controller c))) (vector->list (result-population a))))
    (test-assert "the best too" (controller=? (result-best a) (mirror-controller (result-best a))))
    (test-equal "1 and 2 threads: the same best"
      (controller-hash (result-best a)) (controller-hash (result-best b)))
    (test-assert "without #:mirror the left genomes are not mirror images"
      (let ((plain (quiet (lambda () (evolve tiny #:pop 12 #:generations 3 #:seed 3 #:crossover-dofs 2
                                             #:tournament 3)))))
        (not (every (lambda (c) (controller=? c (mirror-controller c)))
                    (vector->list (result-population plain))))))))

(test-group "errors"
  (test-raises "evolve #:mirror takes #t or #f" 'evomotion-usage-error
               (evolve tiny #:pop 4 #:generations 1 #:mirror 'yes))
  (test-assert "... and says so"
    (string-contains (message-of (lambda () (evolve tiny #:pop 4 #:generations 1 #:mirror 'yes))) "#t or #f"))
  (test-raises "mirror-controller of a non-controller" 'evomotion-usage-error (mirror-controller 42))
  (let ((sims (read-controller (string-append gallery "/walker.gp"))))
    (test-raises "a creature without left and right DOF names" 'evomotion-usage-error (mirror-controller sims)))
  (let ((c (make-controller `((left_a-x . ,(string->genome "(foo)" (operator-set '(+ -) #:inputs '((foo)))))
                              (right_a-x . ,(string->genome "(foo)" (operator-set '(+ -) #:inputs '((foo))))))
                            #:creature 'expression)))
    (test-raises "an input it cannot mirror" 'evomotion-usage-error (mirror-controller c))
    (test-assert "... named in the message"
      (string-contains (message-of (lambda () (mirror-controller c))) "cannot mirror the input (foo)")))
  (let ((c (make-controller `((left_a-q . ,(string->genome "1" (operator-set '(+ -))))
                              (right_a-q . ,(string->genome "1" (operator-set '(+ -)))))
                            #:creature 'expression)))
    (test-assert "a DOF without an axis suffix"
      (string-contains (message-of (lambda () (mirror-controller c))) "does not end in -x, -y or -z"))))

(test-exit "mirror")
