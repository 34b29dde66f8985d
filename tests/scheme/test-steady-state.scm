;;; The asynchronous steady state (evolve #:steady-state #t, docs/evolution.md "Asynchronous
;;; steady state"): under the fixed order (#:arrival 'in-order) the same files at 1 and 2
;;; threads; a run in the machine's order ('any) replayed from its arrivals.scm gives the same
;;; files; checkpoints hold the arrivals and the children in flight, and resume is exact; bad
;;; settings are refused by evolve before any work; a generational run is unchanged.
(use-modules (srfi srfi-64) (srfi srfi-1) (ice-9 textual-ports) (evomotion) (evomotion primitives) (harness))

(test-begin "steady-state")

(define task (task-with walk-task #:max-steps 150))

(define (quiet thunk)
  "THUNK's value, its output swallowed."
  (let ((value #f))
    (with-output-to-string (lambda () (set! value (thunk))))
    value))

(define (file-text file) (call-with-input-file file get-string-all))

(define* (steady-run #:key (threads 1) (arrival 'in-order) (in-flight 5) (generations 5) (checkpoint #f) (out #f)
                     (stop #f) (arrivals #f))
  (quiet (lambda ()
           (apply evolve task #:pop 16 #:generations generations #:seed 7 #:threads threads #:tournament 3
                  #:steady-state #t #:in-flight in-flight #:arrival arrival
                  #:checkpoint checkpoint #:overwrite #t #:keep 10 #:out out
                  #:on-generation (and stop (lambda (e) (and (= (assq-ref e 'generation) stop) 'stop)))
                  (if arrivals (list #:arrivals arrivals) '())))))

(define (same-files? a b names)
  (every (lambda (name) (string=? (file-text (string-append a "/" name)) (file-text (string-append b "/" name))))
         names))

(define (checkpoint-names dir)
  (sort (filter (lambda (f) (string-prefix? "checkpoint-" f)) (scandir* dir)) string<?))

(define (scandir* dir)
  (let ((d (opendir dir)))
    (let loop ((acc '()))
      (let ((e (readdir d)))
        (if (eof-object? e) (begin (closedir d) acc) (loop (if (member e '("." "..")) acc (cons e acc))))))))

(define (read-cp file)
  (read-checkpoint file (lambda (text) (%string->controller text (task-operators task) "cp"))))

(define (arrivals-of dir) (cdr (call-with-input-file (string-append dir "/arrivals.scm") read)))

(define outputs '("best.gp" "best-ever.gp" "stats.tsv" "arrivals.scm"))

(test-group "the fixed order: the same files at 1 and 2 threads"
  (let* ((one (temp-file "steady-t1")) (two (temp-file "steady-t2"))
         ;; inside the out directory, as the example scripts keep them: the checkpoints record #:out as ".."
         (cp1 (string-append one "/checkpoints")) (cp2 (string-append two "/checkpoints")))
    (steady-run #:threads 1 #:out one #:checkpoint cp1)
    (steady-run #:threads 2 #:out two #:checkpoint cp2)
    (test-assert "best.gp, best-ever.gp, stats.tsv and arrivals.scm" (same-files? one two outputs))
    (test-equal "every checkpoint, byte for byte" (map (lambda (f) (file-text (string-append cp1 "/" f))) (checkpoint-names cp1))
      (map (lambda (f) (file-text (string-append cp2 "/" f))) (checkpoint-names cp2)))
    (test-equal "in-order: children arrive in the order they were bred" (iota (* 16 4)) (arrivals-of one))
    (test-equal "stats.tsv has a row per generation: every 16 arrivals count as one" 6
      (length (string-split (string-trim-right (file-text (string-append one "/stats.tsv"))) #\newline)))))

(test-group "the machine's order, recorded and replayed"
  (let* ((live (temp-file "steady-any")) (again (temp-file "steady-replay"))
         (cp-live (string-append live "/checkpoints")) (cp-again (string-append again "/checkpoints")))
    (let ((r (steady-run #:threads 2 #:arrival 'any #:in-flight 6 #:out live #:checkpoint cp-live)))
      (let ((order (arrivals-of live)))
        (test-equal "the log has one arrival per child bred: pop x (generations - 1)" (* 16 4) (length order))
        (test-equal "each child arrives once" (length order) (length (delete-duplicates order)))
        (test-assert "every child arrives after it was bred (at most in-flight - 1 + its place)"
          (every (lambda (id place) (< id (+ place 6))) order (iota (length order))))
        (test-equal "the settings record the mode (arrival 'any, the default, as no entry)" '(#t 6 #f)
          (map (lambda (k) (assq-ref (result-settings r) k)) '(steady-state in-flight arrival)))))
    (steady-run #:threads 1 #:arrival 'any #:in-flight 6 #:out again #:checkpoint cp-again
                #:arrivals (string-append live "/arrivals.scm"))
    (test-assert "replayed from arrivals.scm at another thread count: the same files" (same-files? live again outputs))
    (test-equal "and the same checkpoints" (map (lambda (f) (file-text (string-append cp-live "/" f))) (checkpoint-names cp-live))
      (map (lambda (f) (file-text (string-append cp-again "/" f))) (checkpoint-names cp-again)))
    (let ((other (temp-file "steady-replay-list")))
      (steady-run #:threads 2 #:arrival 'any #:in-flight 6 #:out other #:arrivals (arrivals-of live))
      (test-assert "a log given as a list replays the same" (same-files? live other outputs)))))

(test-group "checkpoints hold the arrivals and the children in flight; resume is exact"
  (let ((whole (temp-file "steady-whole")) (dir (temp-file "steady-cp")) (resumed (temp-file "steady-resumed")))
    (steady-run #:generations 6 #:out whole)
    (steady-run #:generations 6 #:checkpoint dir #:stop 2)
    (let* ((cp (read-cp (format #f "~a/checkpoint-000002.scm" dir)))
           (steady (checkpoint-ref cp 'steady)))
      (test-equal "generation 2's checkpoint: 32 arrivals, 36 bred, 4 in flight" '(32 36 4)
        (list (length (assq-ref steady 'arrivals)) (assq-ref steady 'bred) (length (assq-ref steady 'in-flight))))
      (test-equal "the children in flight are those bred and not arrived" '(32 33 34 35)
        (map car (assq-ref steady 'in-flight))))
    (quiet (lambda () (resume dir #:threads 2 #:out resumed)))
    (test-assert "resumed at another thread count: the uninterrupted run's files" (same-files? whole resumed outputs)))
  (let ((dir (temp-file "steady-any-cp-stop")) (resumed (temp-file "steady-any-resumed")) (replay (temp-file "steady-any-rp")))
    (steady-run #:generations 6 #:threads 2 #:arrival 'any #:in-flight 6 #:checkpoint dir #:stop 3)
    (quiet (lambda () (resume dir #:threads 2 #:out resumed)))
    (steady-run #:generations 6 #:threads 1 #:arrival 'any #:in-flight 6 #:out replay
                #:arrivals (string-append resumed "/arrivals.scm"))
    (test-assert "the machine's order, stopped and resumed: its arrivals.scm (the whole run's) replays it"
      (same-files? resumed replay outputs))))

(test-group "interrupt-evolution stops a steady-state run at its generation's end"
  (let ((r (quiet (lambda () (evolve task #:pop 16 #:generations 6 #:seed 7 #:threads 2 #:tournament 3 #:steady-state #t
                                     #:on-generation (lambda (e) (when (= (assq-ref e 'generation) 2) (interrupt-evolution)) #f))))))
    (test-assert "interrupted" (result-interrupted? r))
    (test-equal "after generation 2" 2 (result-generation r))
    (test-equal "with its history" 3 (length (result-history r)))))

(test-group "an expression task: children arrive as they are sent"
  (let* ((points '(-1.0 -0.5 0.0 0.5 1.0))
         (square (make-expression-task #:inputs '(x) #:operators '(+ - *) #:constant-share 0
                                       #:fitness (lambda (c phase)
                                                   (- (apply + (map (lambda (x) (abs (- (genome-eval (controller-genome c 'f) (list x))
                                                                                        (* x x))))
                                                                    points))))))
         (out (temp-file "steady-expression"))
         (r (quiet (lambda () (evolve square #:pop 100 #:generations 10 #:seed 1 #:max-size 30 #:steady-state #t
                                      #:out out)))))
    (test-assert "finds x^2 exactly" (= 0 (result-best-fitness r)))
    (test-equal "in-flight 0 is 1 for an expression task (no evaluator)" 1 (assq-ref (result-settings r) 'in-flight))
    (test-equal "the order is the order bred" (iota 900) (arrivals-of out))))

(test-group "a generational run is unchanged"
  (let ((r (quiet (lambda () (evolve task #:pop 12 #:generations 2 #:seed 5 #:threads 1)))))
    (test-assert "its settings record none of the steady state's options"
      (not (any (lambda (k) (assq k (result-settings r))) '(steady-state in-flight arrival))))
    (test-assert "#:steady-state #f is the generational run, bit for bit"
      (equal? (result-history r)
              (result-history (quiet (lambda () (evolve task #:pop 12 #:generations 2 #:seed 5 #:threads 1
                                                        #:steady-state #f #:arrival 'in-order #:in-flight 3))))))))

(test-group "bad settings: refused by evolve before any work"
  (for-each (lambda (case)
              (let ((c (condition-of (lambda () (apply evolve task #:pop 12 #:generations 2 #:threads 1 (car case))))))
                (test-equal (format #f "~s is refused by evolve" (car case)) '(evomotion-usage-error "evolve")
                  (and c (list (car c) (cadr c))))
                (test-assert (format #f "~s: the message says ~s" (car case) (cadr case))
                  (and c (string-contains (apply format #f (caddr c) (cadddr c)) (cadr case))))))
            '(((#:steady-state 1) "breeding option steady-state must be #t or #f, not 1")
              ((#:steady-state #t #:in-flight -1) "breeding options: in-flight must be in [0, 1048576]")
              ((#:steady-state #t #:arrival sometimes) "breeding option arrival must be any or in-order, not sometimes")
              ((#:steady-state #t #:islands 2) "#:steady-state #t runs one population: #:islands must be 1")
              ((#:steady-state #t #:limit dynamic) "#:steady-state #t takes a fixed limit")
              ((#:steady-state #t #:tune-every 2) "#:steady-state #t does not combine with #:tune-every")
              ((#:steady-state #t #:mirror #t) "#:steady-state #t does not combine with #:mirror #t")
              ((#:arrivals (0 1 2)) "#:arrivals (an arrival log) needs #:steady-state #t")
              ((#:steady-state #t #:arrivals (0 -1)) "#:arrivals must be a list of child ids")))
  (let ((c (condition-of (lambda () (quiet (lambda () (evolve task #:pop 12 #:generations 2 #:threads 1 #:steady-state #t
                                                              #:in-flight 2 #:arrivals '(0 5 1))))))))
    (test-assert "a log naming a child not in flight is refused, naming it"
      (and c (equal? (cadr c) "evolve")
           (string-contains (apply format #f (caddr c) (cadddr c)) "names child 5 at arrival 1, which is not in flight"))))
  (let ((c (condition-of (lambda () (quiet (lambda () (evolve task #:pop 12 #:generations 2 #:threads 1 #:steady-state #t
                                                              #:in-flight 2 #:arrivals '(0 1))))))))
    (test-assert "a log that ends early is refused"
      (and c (string-contains (apply format #f (caddr c) (cadddr c)) "ends at arrival 2 of 12"))))
  (test-assert "the docstring names every steady-state keyword"
    (every (lambda (k) (string-contains (procedure-documentation evolve) k))
           '("#:steady-state" "#:in-flight" "#:arrival" "#:arrivals"))))

(test-exit "steady-state")
