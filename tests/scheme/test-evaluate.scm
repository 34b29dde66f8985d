;;; Scoring one controller (evaluate), the stale-fitness check of read-controller, and the hall
;;; of fame (result-best-ever, best-ever.gp, carried by checkpoints): docs/scheme.md, "Scoring
;;; one controller" and "Evolve".
(use-modules (srfi srfi-64) (srfi srfi-1) (ice-9 textual-ports) (evomotion) (harness))

(test-begin "evaluate")

(define (quietly thunk) (let ((v #f)) (with-output-to-string (lambda () (set! v (thunk)))) v))
(define (warnings-of thunk)
  "What THUNK prints on the warning port."
  (call-with-output-string (lambda (port) (parameterize ((current-warning-port port)) (thunk)))))
(define task (task-with walk-task #:max-steps 150))
(register-task! task 'evaluate-walk)
(define dir (temp-file "evaluate"))
(define r (quietly (lambda () (evolve task #:pop 12 #:generations 4 #:seed 2 #:threads 2 #:out dir))))
(define best-file (string-append dir "/best.gp"))

(test-group "evaluate: one call gives fitness, distance, exit and steps"
  (let* ((e (evaluate best-file))
         (run (result-best-run r)))
    (test-eqv "the fitness of a best.gp is the one evolve recorded" (result-best-fitness r) (assq-ref e 'fitness))
    (test-eqv "at the file's phase" (gritz-phase 3 4) (assq-ref e 'phase))
    (test-eqv "the distance is the history's" (assq-ref (last (result-history r)) 'distance) (assq-ref e 'distance))
    (test-eqv "the steps" (run-steps run) (assq-ref e 'steps))
    (test-eq "the exit" (run-exit-reason run) (assq-ref e 'exit))
    (test-equal "the terms" (result-best-terms r) (assq-ref e 'terms))
    (test-eqv "the recorded fitness" (result-best-fitness r) (assq-ref e 'recorded-fitness))
    (test-eq "which it matches" #t (assq-ref e 'recorded-matches)))
  (let ((e (evaluate (result-best r) task #:phase 1)))
    (test-eqv "#:phase 1 weighs every style point fully"
      (+ (result-best-fitness r) (* (- 1 (gritz-phase 3 4)) (apply + (map cdr (result-best-terms r)))))
      (assq-ref e 'fitness))
    (test-assert "and says nothing of a match at another phase" (not (assq 'recorded-matches e))))
  (let* ((quartic (make-expression-task #:name 'evaluate-x #:inputs '(x) #:dofs '(f) #:operators '(+ - * /)
                                        #:fitness (lambda (c phase) (- (abs (- (genome-eval (controller-genome c 'f) '(2)) 4))))))
         (c (make-controller (list (cons 'f (string->genome "(+ x x)" (task-operators quartic)))) #:creature 'expression))
         (e (evaluate c quartic)))
    (test-assert "an expression task: its fitness" (zero? (assq-ref e 'fitness)))
    (test-assert "and no run columns" (not (assq 'steps e))))
  (test-raises "a number is not a controller" 'evomotion-usage-error (evaluate 5))
  (test-assert "naming evaluate and what it expects"
    (let ((c (condition-of (lambda () (evaluate 5)))))
      (and (equal? (cadr c) "evaluate") (string-contains (car (cadddr c)) "a controller or a .gp file name"))))
  (test-raises "a bad phase" 'evomotion-usage-error (evaluate best-file #:phase 2))
  (test-raises "a bad task" 'evomotion-usage-error (evaluate best-file 'walk)))

(test-group "read-controller says when a file's fitness is stale"
  (let* ((text (call-with-input-file best-file get-string-all))
         (edited (temp-file "edited.gp"))
         (dof (symbol->string (car (task-dofs task))))
         (at (string-contains text (string-append "(dof " dof " ")))
         (end (string-index text #\newline at)))
    (test-assert "best.gp records the hash of its genomes" (string-contains text "(genomes-hash "))
    (test-assert "read back unedited: no warning, its fitness kept"
      (let* ((warn (warnings-of (lambda () (read-controller best-file)))))
        (and (string-null? warn) (assq 'fitness (controller-meta (read-controller best-file))))))
    (call-with-output-file edited
      (lambda (port)
        (display (string-append (substring text 0 at) "(dof " dof " 0.25)" (substring text end)) port)))
    (let* ((c #f)
           (warn (warnings-of (lambda () (set! c (read-controller edited))))))
      (test-assert "edited: read-controller warns, naming the file and the recorded fitness"
        (and (string-contains warn "read-controller") (string-contains warn edited)
             (string-contains warn "its genomes are not those its recorded fitness")))
      (test-assert "and drops the stale fitness" (not (assq 'fitness (controller-meta c))))
      (test-assert "keeping the rest" (assq 'generation (controller-meta c)))
      (test-assert "evaluate scores the edited genomes, with no recorded fitness to match"
        (and (real? (assq-ref (evaluate c task) 'fitness)) (not (assq 'recorded-fitness (evaluate c task))))))))

(test-group "the hall of fame"
  (let* ((champ (result-best-ever r))
         (key (lambda (e) (+ (assq-ref e 'best) (* (- 1 (assq-ref e 'phase)) (apply + (map cdr (assq-ref e 'terms)))))))
         (keys (map key (result-history r)))
         (g (list-index (lambda (k) (= k (apply max keys))) keys)))
    (test-assert "result-best-ever is a controller" (controller? champ))
    (test-eqv "its fitness is the best of the generations' bests at phase 1" (apply max keys) (result-best-ever-fitness r))
    (test-eqv "from that generation" g (assq-ref (controller-meta champ) 'generation))
    (test-eqv "and (evaluate C #:phase 1) gives it" (result-best-ever-fitness r) (assq-ref (evaluate champ task #:phase 1) 'fitness))
    (test-assert "#:out writes it as best-ever.gp"
      (controller=? champ (read-controller (string-append dir "/best-ever.gp"))))
    (test-eqv "with its phase-1 fitness" (result-best-ever-fitness r)
      (assq-ref (controller-meta (read-controller (string-append dir "/best-ever.gp"))) 'best-ever-fitness)))
  ;; A task whose fitness falls with the phase, so that generation 0's best is the champion:
  ;; a run stopped after generation 2 and resumed keeps it (the checkpoint carries it).
  (let* ((fading (make-task #:name 'fading #:max-steps 40 #:style-points '()
                            #:fitness (lambda (run phase) (- 1.0 phase))))
         (cp (temp-file "hall-cp"))
         (part (quietly (lambda () (evolve fading #:pop 6 #:generations 5 #:seed 5 #:threads 2 #:checkpoint cp
                                           #:on-generation (lambda (e) (and (= (assq-ref e 'generation) 2) 'stop))))))
         (resumed (quietly (lambda () (resume cp #:task fading #:threads 2)))))
    (test-assert "the part run stopped early" (not (result-complete? part)))
    (test-assert "its checkpoint holds the champion"
      (string-contains (call-with-input-file (car (checkpoint-files cp)) get-string-all) "\n(champion ("))
    (test-assert "the resumed run completed" (result-complete? resumed))
    (test-eqv "its champion is still generation 0's" 0 (assq-ref (controller-meta (result-best-ever resumed)) 'generation))
    (test-eqv "with fitness 1 at phase 1 (phase 0's 1 - 0)" 1.0 (result-best-ever-fitness resumed))
    (test-assert "while its last best is generation 4's" (< (result-best-fitness resumed) 0.2))))

(test-group "help in the REPL: docstrings"
  (let ((undocumented '()) (unnamed '()))
    (module-for-each
     (lambda (sym var)
       (let ((v (and (variable-bound? var) (variable-ref var))))
         (when (procedure? v)
           (let ((doc (procedure-documentation v)))
             (if (not (string? doc))
                 (set! undocumented (cons sym undocumented))
                 (let ((arglist (procedure-property v 'arglist)))
                   (when arglist
                     (for-each (lambda (k)
                                 (let ((k (if (pair? k) (car k) k)))
                                   (unless (string-contains doc (format #f "~s" k))
                                     (set! unnamed (cons (cons sym k) unnamed)))))
                               (caddr arglist)))))))))
     (resolve-interface '(evomotion)))
    (test-equal "every exported procedure of (evomotion) has a docstring" '() undocumented)
    (test-equal "every keyword of a checked procedure is named in its docstring" '() unnamed))
  (test-assert "resume's docstring ends with its usage, every keyword with its default"
    (string-contains (procedure-documentation resume)
                     "Usage: (resume DIR #:task #f #:threads 0 #:on-generation #f #:out 'recorded #:progress #t #:keep 3"))
  (test-assert "an optional argument shows in brackets"
    (string-contains (procedure-documentation evaluate) "Usage: (evaluate CONTROLLER [TASK] #:phase #f)")))

(test-group "documented accessors"
  (test-assert ",describe result-best has a docstring" (string? (procedure-documentation result-best)))
  (test-assert "task-fitness too" (string? (procedure-documentation task-fitness)))
  (test-raises "a non-result is a usage error" 'evomotion-usage-error (result-best 5))
  (test-assert "naming result-best"
    (equal? "result-best" (cadr (condition-of (lambda () (result-best 5)))))))

(test-exit "evaluate")
