;;; tests/scheme/test-faults.scm: misuse and faults.
;;; Each case once crashed, lost data or misbehaved silently.
;;; docs/reliability.md lists the promises these tests prove.
(use-modules (srfi srfi-1) (srfi srfi-64) (ice-9 textual-ports) (ice-9 control) (ice-9 format)
             (ice-9 regex) (ice-9 popen)
             (evomotion) (harness)
             ((evomotion primitives) #:select (%raise-interrupt %catch-interrupts)))

(define (key-of c) (and (pair? c) (car c)))
(define (message-of c) (and (pair? c) (evomotion-error? c) (evomotion-error-message c)))
(define (usage-error-saying? c . words)
  "True if C is an evomotion-usage-error whose message contains every string in WORDS."
  (and (eq? (key-of c) 'evomotion-usage-error)
       (every (lambda (w) (string-contains (message-of c) w)) words)))
(define (quiet thunk)
  "THUNK's value and what it printed, as (VALUE . OUTPUT)."
  (let* ((value #f) (out (with-output-to-string (lambda () (set! value (thunk))))))
    (cons value out)))
(define (write-text file text)
  (call-with-output-file file (lambda (port) (display text port)) #:encoding "UTF-8"))
(define (read-text file) (call-with-input-file file get-string-all #:encoding "UTF-8"))
(define (splice text from to replacement)
  "TEXT with the part from the first FROM up to (not including) the next TO replaced."
  (let* ((a (string-contains text from)) (b (string-contains text to a)))
    (string-append (substring text 0 a) replacement (substring text b))))
(define (dead-pid)
  "The PID of a process that has exited."
  (let* ((port (open-input-pipe "echo $$"))
         (pid (string->number (string-trim-right (get-string-all port)))))
    (close-pipe port)
    pid))

(define task (task-with walk-task #:max-steps 20))
(define (tiny . args)
  "A tiny, quiet evolve of TASK with ARGS."
  (apply evolve task #:pop 6 #:generations 2 #:seed 5 #:threads 1 #:progress #f args))

(test-begin "faults")

;;; Genome-eval of a deep genome recursed on the C stack.
(test-group "a 200,000-deep genome evaluates"
  (let* ((ops (operator-set '(abs sin) #:inputs '(x)))
         (deep (random-genome ops #:method 'full #:limit-type 'depth #:limit 200000)))
    (test-equal "it is that deep" 200000 (genome-depth deep))
    (test-assert "genome-eval returns a finite value" (real? (genome-eval deep '(0.5))))
    (test-equal "the same as genome-eval-rows" (genome-eval deep '(0.5))
      (f64vector-ref (genome-eval-rows deep '((0.5))) 0))
    ;; A genome deeper than a .gp file holds is refused when written, not lost later.
    (test-assert "writing it refuses, naming the depth"
      (let ((c (condition-of (lambda () (controller->string (make-controller (list (cons 'f deep)) #:creature 'expression))))))
        (and (eq? (key-of c) 'evomotion-usage-error) (string-contains (message-of c) "200000 levels deep"))))))

;;; Every keyword is checked before any work.
(test-group "keywords are checked before any work"
  (let ((dir (temp-file "keep")))
    (test-assert "#:keep -1" (usage-error-saying? (condition-of (lambda () (tiny #:checkpoint dir #:keep -1))) "#:keep" "-1"))
    (test-assert "#:keep 0" (usage-error-saying? (condition-of (lambda () (tiny #:checkpoint dir #:keep 0))) "#:keep"))
    (test-assert "#:keep 1.5" (usage-error-saying? (condition-of (lambda () (tiny #:checkpoint dir #:keep 1.5))) "#:keep"))
    (test-assert "nothing was written" (not (file-exists? dir))))
  (test-assert "#:checkpoint \"\"" (usage-error-saying? (condition-of (lambda () (tiny #:checkpoint ""))) "#:checkpoint"))
  (test-assert "#:checkpoint naming a file"
    (let ((file (temp-file "a-file")))
      (write-text file "x")
      (usage-error-saying? (condition-of (lambda () (tiny #:checkpoint file))) "not a directory")))
  (test-assert "an unknown keyword is named with the valid ones"
    (usage-error-saying? (condition-of (lambda () (evolve task #:popsize 60))) "evolve" "#:popsize" "#:pop" "#:generations" "#:checkpoint"))
  (test-assert "resume too" (usage-error-saying? (condition-of (lambda () (resume "x" #:gens 2))) "resume" "#:gens" "#:generations"))
  (test-assert "a stray value" (usage-error-saying? (condition-of (lambda () (evolve task 60))) "60"))
  (test-assert "#:pop \"60\" shows the value" (usage-error-saying? (condition-of (lambda () (evolve task #:pop "60"))) "#:pop" "\"60\""))
  (test-assert "#:oversize 'foo names evolve" (usage-error-saying? (condition-of (lambda () (tiny #:oversize 'foo))) "breeding option oversize must be" "foo"))
  (test-equal "in procedure evolve" "evolve" (cadr (condition-of (lambda () (tiny #:oversize 'foo)))))
  (test-assert "#:seeds given one controller" (usage-error-saying? (condition-of (lambda () (tiny #:seeds (random-controller task)))) "#:seeds"))
  (test-assert "#:elitism above #:pop" (usage-error-saying? (condition-of (lambda () (tiny #:elitism 7))) "#:elitism"))
  (test-assert "#:seed -1" (usage-error-saying? (condition-of (lambda () (tiny #:seed -1))) "#:seed"))
  (test-assert "a depth limit a .gp file cannot hold"
    (usage-error-saying? (condition-of (lambda () (tiny #:limit 'depth #:max-size 100000))) "max-size of a depth limit" "998"))
  (test-assert "random-controller of a symbol names itself"
    (usage-error-saying? (condition-of (lambda () (random-controller 'walk-task))) "task"))
  (test-equal "in procedure random-controller" "random-controller" (cadr (condition-of (lambda () (random-controller 'walk-task))))))

;;; Continuations and escapes through C++ callbacks.
(test-group "continuations through C++ frames"
  (let* ((walker (data-file "sims-walker.gp"))
         (k #f)
         (entered 0)
         (c (read-controller walker #:inputs (lambda (creature)
                                               (call/cc (lambda (cont) (set! k cont)))
                                               (set! entered (+ entered 1))
                                               (creature-inputs creature)))))
    (test-assert "the read works" (controller? c))
    (test-equal "re-entering the #:inputs continuation is an error, not a crash" 'misc-error
      (key-of (condition-of (lambda () (k #f)))))
    (test-assert "saying it would cross the continuation barrier"
      (let ((args (condition-of (lambda () (k #f)))))
        (string-contains (apply format #f (caddr args) (cadddr args)) "continuation barrier")))
    (test-equal "the callback ran once" 1 entered)
    (test-assert "an escape by call/ec becomes a usage error of read-controller"
      (let ((c (call/ec (lambda (out) (condition-of (lambda () (read-controller walker #:inputs (lambda (cr) (out 'gone)))))))))
        (and (usage-error-saying? c "non-local exit") (equal? (cadr c) "read-controller"))))
    (test-assert "and so does abort-to-prompt"
      (usage-error-saying?
       (call-with-prompt 'faults
         (lambda () (condition-of (lambda () (read-controller walker #:inputs (lambda (cr) (abort-to-prompt 'faults))))))
         (lambda (k) 'escaped))
       "non-local exit"))
    (test-assert "errors still pass through unchanged"
      (eq? 'my-error (key-of (condition-of (lambda () (read-controller walker #:inputs (lambda (cr) (throw 'my-error 1))))))))
    (test-assert "and (exit) in a callback is still a quit"
      (eq? 'quit (key-of (condition-of (lambda () (read-controller walker #:inputs (lambda (cr) (exit 3))))))))))

;;; Scheme callbacks of a run: a fitness function is called from %evaluate (a C++
;;; frame: Guile's continuation barrier bars re-entry); an #:on-generation hook runs in Scheme,
;;; with no C++ frame to bar: re-entering a run that has returned would run the rest of it
;;; again, unlocked, and release a lock no longer its own.
(define (reenter-run checkpoint where)
  "Evolve capturing a continuation in the fitness (WHERE 'fitness) or the #:on-generation hook
('hook), let evolve return, then re-enter it once: (CONDITION RETURNS CHECKPOINT-TEXTS)."
  (let* ((k #f) (returns 0) (texts #f)
         (capture (lambda () (unless k (call/cc (lambda (c) (set! k c))))))
         (t (if (eq? where 'fitness) (task-with task #:fitness (lambda (r p) (capture) 1.0)) task))
         (c (condition-of (lambda ()
                            (evolve t #:pop 4 #:generations 2 #:seed 5 #:threads 1 #:progress #f
                                    #:checkpoint checkpoint
                                    #:on-generation (lambda (entry) (when (eq? where 'hook) (capture)) #t))
                            (set! returns (+ returns 1))))))
    (if (and (not c) (= returns 1))
        (begin
          (set! texts (and checkpoint (map read-text (checkpoint-files checkpoint))))
          (list (condition-of (lambda () (k #f))) returns texts))
        (list c returns texts))))

(test-group "re-entering a continuation captured in a run's callbacks is an error"
  (let* ((dir (temp-file "reenter"))
         (r (reenter-run dir 'hook)))
    (test-assert "from the #:on-generation hook: a usage error of evolve saying so"
      (usage-error-saying? (car r) "re-entering a continuation captured inside evolve" "not supported"))
    (test-equal "evolve returned once, the re-entry did not return again" 1 (cadr r))
    (test-equal "the checkpoints are as the run left them" (caddr r) (map read-text (checkpoint-files dir)))
    (test-assert "no lock is left" (not (file-exists? (string-append dir "/evomotion.lock")))))
  (test-assert "without a checkpoint directory too"
    (usage-error-saying? (car (reenter-run #f 'hook)) "re-entering a continuation" "not supported"))
  (let* ((dir (temp-file "reenter-fitness"))
         (r (reenter-run dir 'fitness)))
    (test-assert "from the fitness: refused (the continuation barrier of %evaluate or the run's guard)"
      (and (memq (key-of (car r)) '(misc-error evomotion-usage-error))
           (or (usage-error-saying? (car r) "not supported")
               (string-contains (apply format #f (caddr (car r)) (cadddr (car r))) "continuation barrier"))))
    (test-equal "the fitness re-entry did not return again" 1 (cadr r))
    (test-equal "and left the checkpoints as they were" (caddr r) (map read-text (checkpoint-files dir)))))

(test-group "an error in a fitness function names the public procedure that called it"
  (let* ((file (temp-file "raising.gp"))
         (raising (task-with task #:fitness (lambda (r p) (car '())))))
    (write-controller (random-controller raising) file)
    (let ((c (condition-of (lambda () (replay file #:task raising)))))
      (test-assert "replay, the file and the cause"
        (and (evomotion-error? c) (equal? "replay" (cadr c))
             (string-contains (evomotion-error-message c) (string-append "the fitness function failed on the controller of " file))
             (string-contains (evomotion-error-message c) "car"))))
    (let ((c (condition-of (lambda () (ablate (random-controller raising) raising)))))
      (test-assert "ablate" (and (evomotion-error? c) (equal? "ablate" (cadr c))
                                 (string-contains (evomotion-error-message c) "the fitness function failed"))))))

;;; The checkpoint directory.
(test-group "a checkpoint directory is never reused silently"
  (let* ((dir (temp-file "reuse"))
         (first (tiny #:checkpoint dir))
         (before (checkpoint-files dir))
         (before-texts (map read-text before))
         (c (condition-of (lambda () (tiny #:checkpoint dir #:seed 6)))))
    (test-equal "the first run's checkpoints" 2 (length before))
    (test-assert "a second run is refused, saying how to resume or choose another directory"
      (usage-error-saying? c "already holds" "resume" "another directory" "#:overwrite #t"))
    (test-equal "and nothing was deleted" before (checkpoint-files dir))
    (test-equal "the checkpoints are unchanged" before-texts (map read-text (checkpoint-files dir)))
    (test-assert "#:overwrite #t replaces them"
      (let ((r (tiny #:checkpoint dir #:seed 6 #:overwrite #t)))
        (and (result-complete? r)
             (equal? '("checkpoint-000001.scm" "checkpoint-000000.scm") (map basename (checkpoint-files dir)))
             (not (equal? before-texts (map read-text (checkpoint-files dir)))))))
    (test-assert "an overwriting run that fails before its first checkpoint keeps the old ones"
      (let* ((old (map read-text (checkpoint-files dir)))
             (bad (task-with task #:fitness (lambda (run phase) (error "no"))))
             (c (condition-of (lambda () (evolve bad #:pop 6 #:generations 2 #:threads 1 #:progress #f
                                                 #:checkpoint dir #:overwrite #t)))))
        (and (fitness-error? c) (equal? old (map read-text (checkpoint-files dir)))))))
  (let ((dir (temp-file "locked")))
    (mkdir dir)
    ;; Another live process holds the lock: our parent (the shell or ctest) is alive.
    (write-text (string-append dir "/evomotion.lock") (format #f "~a~%" (getppid)))
    (test-assert "a directory locked by a live process is refused, naming it"
      (usage-error-saying? (condition-of (lambda () (tiny #:checkpoint dir))) "in use" (number->string (getppid))))
    (test-assert "resume too"
      (begin (tiny #:checkpoint (string-append dir "-copy"))
             (copy-file (string-append dir "-copy/checkpoint-000001.scm") (string-append dir "/checkpoint-000001.scm"))
             (usage-error-saying? (condition-of (lambda () (resume dir))) "in use"))))
  (let ((dir (temp-file "stale")))
    (mkdir dir)
    ;; A lock and a temporary of a process that is gone (a killed run), and the temporary
    ;; of a live writer: the first two are taken over and cleaned, the live one is kept.
    (let ((dead (dead-pid)))
      (write-text (string-append dir "/evomotion.lock") (format #f "~a~%" dead))
      (write-text (format #f "~a/checkpoint-000000.scm.tmp.~a.0" dir dead) "partial")
      (write-text (format #f "~a/checkpoint-000000.scm.tmp.~a.0" dir (getppid)) "in flight")
      (test-assert "a stale lock is taken over" (result-complete? (tiny #:checkpoint dir)))
      (test-assert "the dead writer's temporary is deleted"
        (not (file-exists? (format #f "~a/checkpoint-000000.scm.tmp.~a.0" dir dead))))
      (test-assert "the live writer's temporary is kept"
        (file-exists? (format #f "~a/checkpoint-000000.scm.tmp.~a.0" dir (getppid))))
      (test-assert "the lock is released at the end" (not (file-exists? (string-append dir "/evomotion.lock"))))))
  (let ((dir (temp-file "seven-digits")))
    (mkdir dir)
    (for-each (lambda (name) (write-text (string-append dir "/" name) ""))
              '("checkpoint-999999.scm" "checkpoint-1000000.scm" "checkpoint-000010.scm" "checkpoint-x.scm"))
    (test-equal "checkpoints sort by generation number, 7 digits after 6"
      '("checkpoint-1000000.scm" "checkpoint-999999.scm" "checkpoint-000010.scm")
      (map basename (checkpoint-files dir)))))

;;; Whatever evomotion writes, it reads back identically; what it cannot write is
;;; refused at the start.
(test-group "what is written reads back"
  (test-assert "constants beyond 1e12 are refused by operator-set"
    (eq? 'evomotion-usage-error (key-of (condition-of (lambda () (operator-set '(+) #:constants '(-1e13 1)))))))
  (test-assert "and by make-expression-task"
    (eq? 'evomotion-usage-error
         (key-of (condition-of (lambda () (make-expression-task #:constants '(0 2e12) #:fitness (lambda (c p) 0)))))))
  (test-assert "constants at 1e12 are accepted" (operator-set? (operator-set '(+) #:constants '(-1e12 1e12))))
  (let ((c (random-controller task)))
    (test-assert "a metadata symbol with ';' is refused, not truncated"
      (usage-error-saying? (condition-of (lambda () (controller->string c #:meta (list (cons 'task (string->symbol "walk;v2"))))))
                           "walk;v2"))
    (test-assert "and one with ')'"
      (usage-error-saying? (condition-of (lambda () (controller->string c #:meta (list (cons 'note (string->symbol "a)b")))))) "a)b"))
    (test-assert "evolve refuses a task name that a .gp file cannot hold"
      (usage-error-saying? (condition-of (lambda () (evolve (task-with task #:name (string->symbol "walk;v2")) #:pop 2 #:generations 1)))
                           "task's name"))
    (test-assert "a hand-written .gp with unreadable metadata: controller-meta gives its text"
      (let ((file (temp-file "meta.gp")))
        (write-text file "(controller (creature sims) (operators +) (constants -1 1)
  (dof left-shoulder-z 1) (dof left-shoulder-y 1) (dof left-elbow 1)
  (dof right-shoulder-z 1) (dof right-shoulder-y 1) (dof right-elbow 1)
  (meta (note #{x)))")
        (equal? '((note . "#{x")) (controller-meta (read-controller file))))))
  (test-assert "make-controller for an unknown creature is refused"
    (let ((g (string->genome "(+ 1 2)")))
      (usage-error-saying? (condition-of (lambda () (make-controller (list (cons 'f g)) #:creature 'moon))) "moon")))
  ;; The property: random controllers (full trees of depth 7, ramped ones up to the default
  ;; 200 nodes), with metadata at its bounds, write and read back to equal controllers,
  ;; identical text and equal metadata.
  (let* ((ops (task-operators task))
         (cases (append-map (lambda (seed)
                              (list (random-controller task #:seed seed #:index seed #:limit 'depth #:max-size 7
                                                       #:init-min 7 #:init-max 7)
                                    (random-controller task #:seed seed #:index seed #:max-size 200 #:init-max 8)))
                            (iota 10)))
         (meta `((fitness . -1e300) (generation . 999999999) (seed . ,(- (expt 2 64) 1))
                 (task . walk-task) (note . (a (b 2.5) c)) (tiny . 5e-324)))
         (bad (filter (lambda (c)
                        (let* ((text (controller->string c #:meta meta))
                               (file (temp-file "round.gp")))
                          (write-controller c file #:meta meta)
                          (let ((back (read-controller file)))
                            (not (and (controller=? c back) (string=? text (read-text file))
                                      (string=? text (controller->string back))
                                      (equal? meta (controller-meta back)))))))
                      cases)))
    (test-equal "20 random controllers at the limits' bounds round-trip" 0 (length bad)))
  (test-assert "a genome at the deepest a .gp file holds round-trips"
    (let* ((ops (operator-set '(abs) #:inputs '() #:constants '(1 1)))
           (g (string->genome (string-append (string-concatenate (make-list 997 "(abs ")) "1"
                                             (make-string 997 #\))) ops))
           (c (make-controller (list (cons 'f g)) #:creature 'expression))
           (text (controller->string c)))
      (and (= 998 (genome-depth g))
           (controller=? c (read-controller (let ((f (temp-file "deep.gp"))) (write-text f text) f) #:inputs '()))))))

;;; (exit -1) from a script.
(test-group "exit statuses"
  (test-equal "(exit -1) gives 255" 255 (car (run-command (format #f "~a -c '(exit -1)'" (evomotion-binary)))))
  (let ((quit-status (@@ (evomotion main) quit-status)))
    (test-equal "the statuses of (exit 3), (exit #f), (exit), (exit 256)" '(3 1 0 0)
      (map quit-status '((3) (#f) () (256))))))

;;; --config NEW.xml --resume with other settings.
(test-group "a config that differs from the checkpoint is refused"
  (let* ((config (string-append (dirname (dirname (data-file "x"))) "/../examples/thesis-config.xml"))
         (out (temp-file "config-out"))
         (checkpoints (string-append out "/checkpoints")))
    (mkdir out)
    (tiny #:checkpoint checkpoints)
    (let ((c (condition-of (lambda () (quiet (lambda () (run-config-experiment config out #:resume? #t)))))))
      ;; not the population: like the generations, a run keeps its own (--pop and --generations
      ;; override the config's at the start, and --resume takes neither from it)
      (test-assert "naming the differences" (usage-error-saying? c "differs" "max-steps 2500 (checkpoint: 20)"))
      (test-assert "but not the population" (not (usage-error-saying? c "population"))))
    (test-assert "without --resume the directory is not reused"
      (usage-error-saying? (condition-of (lambda () (quiet (lambda () (run-config-experiment config out)))))
                           "--resume" "--overwrite"))))

(test-group "a config whose operators differ from the checkpoint's is refused"
  ;; The same small run's settings, first as they were, then without ABS.
  (let* ((example (read-text (string-append (dirname (dirname (data-file "x"))) "/../examples/thesis-config.xml")))
         (small (fold (lambda (edit text)
                        (let ((at (string-contains text (car edit))))
                          (string-append (substring text 0 at) (cdr edit)
                                         (substring text (+ at (string-length (car edit)))))))
                      example
                      '(("<Generations> 5 " . "<Generations> 1 ") ("<PopulationSize> 10 " . "<PopulationSize> 4 ")
                        ("<MaxSimSteps> 2500 " . "<MaxSimSteps> 20 "))))
         (same (temp-file "config-same.xml"))
         (fewer (temp-file "config-fewer.xml"))
         (out (temp-file "config-operators")))
    (write-text same small)
    (let ((at (string-contains small "<UnaryOperator> ABS </UnaryOperator>")))
      (write-text fewer (string-append (substring small 0 at) (substring small (+ at 36)))))
    (mkdir out)
    (quiet (lambda () (run-config-experiment same out #:threads 1)))
    (test-assert "the same config resumes"
      (quiet (lambda () (run-config-experiment same out #:resume? #t #:threads 1))))
    (test-assert "one without abs is refused, naming both operator sets"
      (usage-error-saying? (condition-of (lambda () (quiet (lambda () (run-config-experiment fewer out #:resume? #t)))))
                           "differs" "operators (+ - * / iflz) (checkpoint: (+ - * / abs iflz))"))))

;;; Resume validates what it uses and says what is wrong.
(test-group "resume validates the checkpoint and its arguments"
  (let* ((dir (temp-file "validate"))
         (straight (tiny #:generations 3))
         (stopped (tiny #:generations 3 #:checkpoint dir)))
    (define newest (string-append dir "/checkpoint-000002.scm"))
    (define original (read-text newest))
    (define (resume-with text)
      (write-text newest text)
      (quiet (lambda () (resume dir #:threads 1 #:progress #f))))
    (define (without-checksum text)
      (regexp-substitute/global #f "\\(checksum [^)]*\\)\n" text 'pre 'post))
    (define (same? a b) (equal? (result-history a) (result-history b)))
    ;; The newest checkpoint is the last generation: resume re-scores it; with it unusable,
    ;; resume falls back to generation 1's checkpoint and runs generation 2 again.
    (for-each
     (lambda (case)
       (let* ((label (car case)) (text ((cadr case) original)) (why (caddr case))
              (r (resume-with text)))
         (test-assert (string-append label ": says why") (string-contains (cdr r) why))
         (test-assert (string-append label ": falls back to the previous checkpoint")
           (string-contains (cdr r) "using the previous checkpoint"))
         (test-assert (string-append label ": and ends as the straight run") (same? straight (car r)))))
     `(("a changed byte" ,(lambda (t) (regexp-substitute #f (string-match "\\(generation 2\\)" t) 'pre "(generation 1)" 'post))
        "checksum mismatch")
       ("a negative seed" ,(lambda (t) (regexp-substitute #f (string-match "\\(seed \\. 5\\)" (without-checksum t))
                                                          'pre "(seed . -5)" 'post))
        "setting seed is -5")
       ("generation as a string" ,(lambda (t) (regexp-substitute #f (string-match "\\(generation 2\\)" (without-checksum t))
                                                                'pre "(generation \"2\")" 'post))
        "the generation is \"2\"")
       ("elitism above the population" ,(lambda (t) (regexp-substitute #f (string-match "\\(elitism \\. 1\\)" (without-checksum t))
                                                                      'pre "(elitism . 60)" 'post))
        "setting elitism is 60")
       ("an empty history" ,(lambda (t) (splice (without-checksum t) "(history" "(controller" "(history)\n"))
        "the history has 0 entries")
       ("a renamed DOF" ,(lambda (t) (regexp-substitute/global #f "dof left-elbow" (without-checksum t) 'pre "dof left-knee" 'post))
        "DOFs")))
    (write-text newest original)
    (test-assert "the intact checkpoint resumes" (same? straight (car (quiet (lambda () (resume dir #:progress #f)))))))
  (for-each (lambda (g)
              (test-assert (format #f "#:generations ~s is refused" g)
                (usage-error-saying? (condition-of (lambda () (resume "somewhere" #:generations g))) "#:generations")))
            '(0 -1 1.5 "2"))
  (test-assert "(resume \"\")" (usage-error-saying? (condition-of (lambda () (resume ""))) "must not be empty"))
  (test-assert "a missing directory" (usage-error-saying? (condition-of (lambda () (resume "/nonexistent/run"))) "does not exist"))
  (test-assert "a directory without checkpoints"
    (let ((dir (temp-file "empty"))) (mkdir dir) (usage-error-saying? (condition-of (lambda () (resume dir))) "no checkpoint files")))
  (test-assert "an unregistered task says so, not \"no readable checkpoint\""
    (let ((dir (temp-file "unregistered")))
      (evolve (task-with task #:name 'faults-unregistered-task) #:pop 4 #:generations 1 #:threads 1 #:progress #f
              #:checkpoint dir)
      (usage-error-saying? (condition-of (lambda () (quiet (lambda () (resume dir))))) "faults-unregistered-task" "not registered" "register-task!"))))

;;; A fitness returning a string counts as the worst, whatever the style points.
(test-group "non-number fitness with style points"
  (let* ((odd (task-with task #:fitness (lambda (run phase) "not a number")))
         (out (quiet (lambda () (evolve odd #:pop 6 #:generations 2 #:threads 1 #:seed 2))))
         (r (car out)))
    (test-assert "the run ends" (result-complete? r))
    (test-equal "every individual counted as the worst" 6 (assq-ref (last (result-history r)) 'invalid))
    (test-assert "and reported" (string-contains (cdr out) "not a finite real"))))

;;; Keyword errors name the public procedure and its keywords.
(test-group "a keyword without a value names the public procedure and its keywords"
  (for-each (lambda (case)
              (test-assert (car case)
                (usage-error-saying? (condition-of (cadr case)) (car case) "has no value" (caddr case))))
            `(("evolve" ,(lambda () (evolve task #:pop)) "#:generations")
              ("resume" ,(lambda () (resume "x" #:generations)) "#:threads")
              ("random-controller" ,(lambda () (random-controller task #:seed)) "#:max-size")
              ("record" ,(lambda () (record (random-controller task) task "x.mp4" #:fps)) "#:width")
              ("snapshot" ,(lambda () (snapshot (random-controller task) task "x.png" #:step)) "#:height")
              ("view" ,(lambda () (view (random-controller task) task #:label)) "#:wait")
              ;; make-task and task-with also take every task setting as a keyword
              ("make-task" ,(lambda () (make-task #:friction)) "#:max-steps")
              ("task-with" ,(lambda () (task-with task #:name)) "#:beam-height")))
  ;; The live runs pass their keywords on to evolve and resume, which list theirs; the error
  ;; is the live run's.
  (for-each (lambda (case)
              (test-assert (car case)
                (let ((c (condition-of (cadr case))))
                  (and (usage-error-saying? c "has no value" (caddr case)) (equal? (car case) (cadr c))))))
            `(("start-evolve" ,(lambda () (start-evolve task #:pop)) "#:generations")
              ("start-resume" ,(lambda () (start-resume "x" #:generations)) "#:threads")))
  (test-assert "the checked procedures keep their documentation and keywords"
    (and (string-contains (procedure-documentation evolve) "#:pop")
         (assq #:pop (assq-ref ((@ (ice-9 session) procedure-arguments) evolve) 'keyword))
         (eq? 'record (procedure-name record)))))

;;; Public procedures name themselves; the predicates never raise.
(test-group "type errors name the public procedure"
  (for-each (lambda (case)
              (let ((c (condition-of (cadr case))))
                (test-assert (car case) (and (evomotion-error? c) (equal? (cadr c) (car case))))))
            `(("write-result" ,(lambda () (write-result 5 "x")))
              ("write-result" ,(lambda () (write-result (tiny #:generations 1) "")))
              ("write-stats" ,(lambda () (write-stats '(1 2) (temp-file "stats.tsv"))))
              ("history->tsv" ,(lambda () (history->tsv 5)))
              ("task-with" ,(lambda () (task-with 5 #:max-steps 3)))
              ("register-task!" ,(lambda () (register-task! 5)))))
  (let ((g (string->genome "(+ 1 2)")) (c (random-controller task)))
    (for-each (lambda (pred name)
                (test-equal (format #f "~a of a genome and a controller is #f" name) '(#f #f)
                  (list (pred g) (pred c))))
              (list evomotion-error? evomotion-parse-error? evomotion-usage-error? fitness-error?)
              '(evomotion-error? evomotion-parse-error? evomotion-usage-error? fitness-error?))))

;;; Every public procedure called with bad values. An error that
;;; names a procedure outside the public interface (struct-vtable, car, eval for boot-9's
;;; keyword errors) is a failure. Run in a scratch directory: some calls may write files.
(test-group "bad arguments to every public procedure name a public procedure"
  (let* ((modules '((evomotion genomes) (evomotion operators) (evomotion controllers) (evomotion tasks)
                    (evomotion creatures) (evomotion scenes) (evomotion breeding)
                    (evomotion runs) (evomotion fitness) (evomotion evolve) (evomotion checkpoints)
                    (evomotion errors) (evomotion experiment) (evomotion viewer) (evomotion lineage)
                    (evomotion codegen) (evomotion report) (evomotion ablation) (evomotion edits) (evomotion live)))
         (procedures (append-map (lambda (m)
                                   (let ((iface (resolve-interface m)) (acc '()))
                                     (module-for-each (lambda (sym var)
                                                        (when (procedure? (variable-ref var))
                                                          (set! acc (cons (cons sym (variable-ref var)) acc))))
                                                      iface)
                                     acc))
                                 modules))
         (public (map (lambda (p) (symbol->string (car p))) procedures))
         ;; Not called: they run evolutions, write checkpoints or take any keyword on purpose
         ;; (evolution-options ignores the keywords it does not know; raise-usage-error names
         ;; the procedure it is given).
         (skip '(evolve resume interrupt-evolution ensure-directory write-checkpoint call-with-checkpoint-lock
                        claim-checkpoint-directory evolution-options raise-usage-error run-config-experiment
                        start-evolve start-resume current-live-hook))
         ;; #:width alone is a keyword without a value (boot-9's "Keyword argument has no value").
         (values (list 5 "x" 'sym '() #f -1 1.5 '(1 2) #:width))
         (calls (append (map list values) (append-map (lambda (a) (map (lambda (b) (list a b)) values)) values)))
         (scratch (temp-file "scratch"))
         (here (getcwd))
         (bad '()))
    (mkdir scratch)
    (chdir scratch)
    (for-each
     (lambda (entry)
       (unless (memq (car entry) skip)
         (for-each
          (lambda (args)
            (catch #t
              (lambda () (apply (cdr entry) args))
              (lambda (key . rest)
                (let ((subr (and (pair? rest) (car rest))))
                  ;; boot-9's keyword errors name no procedure in compiled code: a failure too.
                  (when (or (and (eq? key 'keyword-argument-error) (not subr))
                            (and subr (not (eq? key 'wrong-number-of-args))
                                 (not (member (if (symbol? subr) (symbol->string subr) (format #f "~a" subr)) public))))
                    (set! bad (cons (list (car entry) args subr) bad)))))))
          calls)))
     procedures)
    (chdir here)
    (test-assert "more than 100 public procedures were called" (> (length procedures) 100))
    (test-equal "no error names an internal procedure" '() (delete-duplicates (map (lambda (b) (list (car b) (caddr b))) bad)))))

;;; Many DOFs read and print in linear time (40,000 in tests/interp; the time of the
;;; quadratic checks is in the commit message).
(test-group "a .gp file with 2,000 DOFs"
  (let* ((n 2000)
         (text (string-append "(controller (creature expression) (operators +) (constants -1 1)"
                              (string-concatenate (map (lambda (i) (format #f " (dof d~a 1)" i)) (iota n)))
                              ")"))
         (file (temp-file "many.gp")))
    (write-text file text)
    (let ((c (read-controller file #:inputs '())))
      (test-equal "reads all of them" n (length (controller-dofs c)))
      (test-assert "prints and reads back"
        (controller=? c (read-controller (let ((f (temp-file "many2.gp"))) (write-controller c f) f) #:inputs '()))))
    (write-text file (string-append (substring text 0 (- (string-length text) 1)) " (dof d17 2))"))
    (test-assert "a duplicate is still named"
      (string-contains (parse-error-what (condition-of (lambda () (read-controller file #:inputs '())))) "duplicate dof d17"))))

;;; An element with too many attributes (100,000 took tinyxml2 55 s; 2,000 show the cap).
(test-group "XML attributes are capped"
  (let ((file (temp-file "attributes.xml")))
    (write-text file (string-append "<?xml version=\"1.0\"?>\n<Config "
                                    (string-concatenate (map (lambda (i) (format #f "a~a=\"1\" " i)) (iota 2000)))
                                    "/>\n"))
    (let ((c (condition-of (lambda () (read-thesis-config file)))))
      (test-equal "a parse error" 'evomotion-parse-error (key-of c))
      (test-equal "at line 2" 2 (parse-error-line c))
      (test-assert "saying what is wrong" (string-contains (parse-error-what c) "more than 256 attributes")))))

;;; Figures past a stated size, a wall-clock budget per episode, interrupts.
(test-group "costs that amount to a hang"
  (let ((file (temp-file "chain.bvh")))
    (write-text file
                (string-append
                 "HIERARCHY\nROOT j0\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
                 (string-concatenate (map (lambda (i) (format #f "JOINT j~a\n{\n OFFSET 0 1 0\n CHANNELS 3 Zrotation Xrotation Yrotation\n" i))
                                          (iota 400 1)))
                 "End Site\n{\n OFFSET 0 1 0\n}\n"
                 (string-concatenate (make-list 401 "}\n"))
                 "MOTION\nFrames: 1\nFrame Time: 0.01\n"
                 (string-join (make-list (+ 6 (* 3 400)) "0") " ") "\n"))
    (test-assert "a 400-joint chain is refused, stating the size"
      (let ((c (condition-of (lambda () (bvh->creature file)))))
        (and (evomotion-error? c) (string-contains (message-of c) "at most 100")))))
  (let* ((budget (task-with task #:max-steps 100000 #:settings '((episode-seconds . 1e-6))))
         (r (simulate (random-controller budget) budget)))
    (test-equal "a run past its wall-clock budget ends as out-of-time" 'out-of-time (run-exit-reason r))
    (test-assert "flagged as failed" (run-failed? r))
    (test-assert "the budget is a task setting" (equal? 1e-6 (assq-ref (task-settings budget) 'episode-seconds))))
  (test-assert "no budget by default" (not (assq-ref (task-settings task) 'episode-seconds)))
  (test-assert "a bad budget is refused"
    (eq? 'evomotion-usage-error (key-of (condition-of (lambda () (task-with task #:settings '((episode-seconds . -1))))))))
  (dynamic-wind
    (lambda () (%catch-interrupts #t) (%raise-interrupt))
    (lambda ()
      (test-equal "an interrupt stops an episode at its next step" '(interrupted 0)
        (let ((r (simulate (random-controller task) task))) (list (run-exit-reason r) (run-steps r)))))
    (lambda () (%catch-interrupts #f)))
  (test-equal "and is cleared afterwards" 'completed
    (run-exit-reason (simulate (make-controller (map (lambda (d) (cons d (string->genome "0" (task-operators task))))
                                                     (task-dofs task)))
                               (task-with task #:constraints 'none)))))

;;; FIFOs and devices.
(test-group "only regular files are read"
  (let ((fifo (temp-file "fifo.gp")))
    (mknod fifo 'fifo #o600 0)
    (let ((c (condition-of (lambda () (read-controller fifo)))))
      (test-assert "a FIFO is refused at once, named" (and (evomotion-error? c) (string-contains (message-of c) fifo)
                                                          (string-contains (message-of c) "a FIFO"))))
    (test-assert "so is a FIFO named as a checkpoint"
      (let ((dir (temp-file "fifo-run")))
        (mkdir dir)
        (mknod (string-append dir "/checkpoint-000000.scm") 'fifo #o600 0)
        (string-contains (message-of (condition-of (lambda () (quiet (lambda () (resume dir)))))) "no readable checkpoint"))))
  (let ((c (condition-of (lambda () (read-controller "/dev/zero")))))
    (test-assert "/dev/zero is refused, named" (and (evomotion-error? c) (string-contains (message-of c) "/dev/zero")
                                                     (string-contains (message-of c) "character device"))))
  (let ((c (condition-of (lambda () (read-thesis-config "/dev/zero")))))
    (test-assert "by every reader" (and (evomotion-error? c) (string-contains (message-of c) "/dev/zero")))))

;;; A UTF-8 byte order mark.
(test-group "a byte order mark is accepted everywhere"
  (test-equal "in genome text" "(+ 1 2)" (genome->string (string->genome "\ufeff(+ 1 2)")))
  (let ((file (temp-file "bom.gp")))
    (write-text file (string-append "\ufeff" (read-text (data-file "sims-walker.gp"))))
    (test-assert "in a .gp file" (controller=? (read-controller (data-file "sims-walker.gp")) (read-controller file))))
  (let ((c (condition-of (lambda () (string->genome "(+ 1 \ufeff2)")))))
    (test-assert "elsewhere it is named, not shown as an invisible character"
      (and (eq? (key-of c) 'evomotion-parse-error) (string-contains (parse-error-what c) "U+FEFF")))))

(test-exit "faults")
