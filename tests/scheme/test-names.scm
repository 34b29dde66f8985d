;;; Issue 35, item 12: a name a .gp file cannot hold is refused where it enters (interp's one
;;; name rule, is_name_text), not after a run has spent its generations and lost its result to
;;; "bad DOF name": make-expression-task's DOFs and inputs, make-controller's DOFs (and, for a
;;; registered creature, exactly its DOFs), a BVH figure's joint names, an XML controller's dof
;;; attributes (tests/corpus/xml-controller/dof-name-*.xml).
(use-modules (srfi srfi-64) (srfi srfi-1) (ice-9 textual-ports) (evomotion) (harness))

(test-begin "names")

(define (message-of thunk)
  (let ((c (condition-of thunk)))
    (and c (call-with-output-string (lambda (p) (print-exception p #f (car c) (cdr c)))))))

(define (refused name subr thunk)
  (let ((c (condition-of thunk)))
    (test-equal (string-append name ": a usage error") 'evomotion-usage-error (and c (car c)))
    (test-equal (string-append name ": of " subr) subr (and c (cadr c)))))

(define (fitness c p) 0)

(test-group "make-expression-task"
  (for-each (lambda (bad)
              (refused (format #f "DOF ~s" bad) "make-expression-task"
                       (lambda () (make-expression-task #:dofs (list bad) #:fitness fitness)))
              (refused (format #f "input ~s" bad) "make-expression-task"
                       (lambda () (make-expression-task #:inputs (list bad) #:fitness fitness))))
            (list "a(b" "a b" "a;b" "a\"b" "a#b" "a'b" "a,b" "a|b" "a\\b" (string #\a #\x1 #\b) (string #\a #\newline) "" "12" "-1.5"))
  (test-assert "the message names the rule"
    (string-contains (message-of (lambda () (make-expression-task #:dofs '("a(b") #:fitness fitness)))
                     "cannot be written to a .gp file"))
  (test-assert "ordinary names are taken"
    (task? (make-expression-task #:dofs '(f g-2 h_3 a/b *x* <y>) #:inputs '(x y.z) #:fitness fitness)))
  ;; an accepted task's champion writes and reads back
  (let* ((task (make-expression-task #:dofs '(f <y>) #:inputs '(x) #:fitness fitness))
         (c (make-controller (map (lambda (d) (cons d (string->genome "x" (task-operators task)))) (task-dofs task))
                             #:creature 'expression))
         (file (temp-file "names.gp")))
    (write-controller c file)
    (test-equal "its controller reads back" (controller-dofs c) (controller-dofs (read-controller file #:inputs '(x))))))

(test-group "make-controller"
  (let ((g (string->genome "1")))
    (refused "DOF f on 'sims (not a DOF of the creature)" "make-controller"
             (lambda () (make-controller `((f . ,g)) #:creature 'sims)))
    (test-assert "the message lists the creature's DOFs"
      (string-contains (message-of (lambda () (make-controller `((f . ,g)) #:creature 'sims))) "left-shoulder-z"))
    (refused "DOF f with no #:creature (no registered creature has it)" "make-controller"
             (lambda () (make-controller `((f . ,g)))))
    (test-assert "that message says to give #:creature"
      (string-contains (message-of (lambda () (make-controller `((f . ,g))))) "give #:creature"))
    (test-equal "without #:creature, the registered creature with these DOFs" 'sims
      (controller-creature (make-controller (map (lambda (d) (cons d g)) (creature-dofs (sims-creature))))))
    (refused "the sims DOFs out of order" "make-controller"
             (lambda () (make-controller (map (lambda (d) (cons d g)) (reverse (creature-dofs (sims-creature)))))))
    (test-assert "the sims DOFs in order are taken"
      (controller? (make-controller (map (lambda (d) (cons d g)) (creature-dofs (sims-creature))))))
    (test-assert "DOF f on 'expression is taken" (controller? (make-controller `((f . ,g)) #:creature 'expression)))
    (for-each (lambda (bad)
                (refused (format #f "DOF ~s on 'expression" bad) "make-controller"
                         (lambda () (make-controller `((,bad . ,g)) #:creature 'expression))))
              (list "a(b" "a b" (string #\x #\* #\\ #\newline #\/) "#t" "1e3"))))

(test-group "a BVH figure's joint names"
  (let ((text (call-with-input-file (data-file "no-feet.bvh") get-string-all)))
    (for-each (lambda (bad)
                (let ((file (temp-file "bad-name.bvh")))
                  (call-with-output-file file
                    (lambda (p) (display (let ((i (string-contains text "JOINT Elbow")))
                                           (string-append (substring text 0 i) "JOINT " bad
                                                          (substring text (+ i (string-length "JOINT Elbow")))))
                                         p)))
                  (refused (format #f "joint ~s" bad) "bvh->creature" (lambda () (bvh->creature file)))))
            (list (string #\E #\x1 #\l #\b #\o #\w) (string #\E #\x7f) "El'bow" "El#bow" "El|bow"))
    (test-assert "the message escapes the control character"
      (let ((file (temp-file "ctl.bvh")))
        (call-with-output-file file
          (lambda (p) (display (let ((i (string-contains text "JOINT Elbow")))
                                 (string-append (substring text 0 i) "JOINT E" (string #\x1b) "[31mlbow"
                                                (substring text (+ i (string-length "JOINT Elbow")))))
                               p)))
        (let ((m (message-of (lambda () (bvh->creature file)))))
          (and (string-contains m "\\x1b[31m") (not (string-index m #\x1b))))))))

(test-exit "names")
