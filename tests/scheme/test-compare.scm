;;; Runs over seeds and restarts from the shell: quantile, compare-runs and evomotion --compare,
;;; evomotion --resume DIR (docs/scheme.md, "Comparing runs"; docs/tutorial.md).
(use-modules (srfi srfi-64) (srfi srfi-1) (ice-9 textual-ports) (evomotion) (harness))

(test-begin "compare")

(define (message-of thunk)
  (let ((c (condition-of thunk)))
    (and c (call-with-output-string (lambda (p) (print-exception p #f (car c) (cdr c)))))))
(define (slurp file) (call-with-input-file file get-string-all #:encoding "UTF-8"))
(define (quietly thunk) (let ((v #f)) (with-output-to-string (lambda () (set! v (thunk)))) v))
(define task (task-with walk-task #:max-steps 120))
(register-task! task 'compare-walk)

(test-group "quantile"
  ;; Type 7 (numpy's default): numpy.quantile([1, 2, 3, 4], [0.25, 0.5, 0.75]) = 1.75, 2.5, 3.25.
  (test-equal "quartiles of 1 2 3 4" '(1.75 2.5 3.25) (map (lambda (q) (quantile '(4 1 3 2) q)) '(0.25 0.5 0.75)))
  (test-equal "the median of an odd count is its middle value" 7.0 (quantile '(9 7 1) 0.5))
  (test-equal "0 and 1 are the minimum and maximum" '(-2.0 5.0) (list (quantile '(5 -2 0) 0) (quantile '(5 -2 0) 1)))
  (test-raises "an empty list" 'evomotion-usage-error (quantile '() 0.5))
  (test-raises "q outside [0, 1]" 'evomotion-usage-error (quantile '(1 2) 1.5)))

;; Three seeds, 3 generations each, #:out and #:checkpoint in the examples' layout (DIR/checkpoints).
(define (run-dir seed pop)
  (let ((dir (temp-file (format #f "seed-~a" seed))))
    (mkdir dir)
    (cons dir (quietly (lambda () (evolve task #:pop pop #:generations 3 #:seed seed #:threads 1 #:progress #f
                                          #:out dir #:checkpoint (string-append dir "/checkpoints")))))))
(define runs (map (lambda (s) (run-dir s 8)) '(1 2 3)))
(define dirs (map car runs))
(define bests (map (lambda (r) (result-best-fitness (cdr r))) runs))

(test-group "evolve #:out says what it wrote"
  (let* ((dir (temp-file "said"))
         (text (with-output-to-string (lambda () (evolve task #:pop 4 #:generations 1 #:seed 1 #:threads 1 #:out dir)))))
    (test-assert "the last line names the files, report.html first, and the report to open"
      (string-suffix? (format #f "wrote ~a/: report.html, best.gp, best-ever.gp, best.bvh, best.glb, stats.tsv, fitness.svg, run.scm; open ~a/report.html in a browser~%"
                              dir dir)
                      text))
    (test-equal "with #:progress #f nothing is printed" ""
                (with-output-to-string (lambda () (evolve task #:pop 4 #:generations 1 #:seed 1 #:threads 1
                                                          #:progress #f #:out (temp-file "silent")))))))

(test-group "compare-runs"
  (let* ((text #f)
         (table (let ((v #f)) (set! text (with-output-to-string (lambda () (set! v (compare-runs dirs))))) v))
         (best (assq-ref table 'best)))
    (test-equal "one row per run, with its seed" '(1 2 3) (map (lambda (r) (assq-ref r 'seed)) (assq-ref table 'runs)))
    (test-equal "each run's best is its result's best fitness" bests
                (map (lambda (r) (assq-ref r 'best)) (assq-ref table 'runs)))
    (test-equal "the median of the three bests" (quantile bests 0.5) (assq-ref best 'median))
    (test-equal "the minimum and maximum" (list (apply min bests) (apply max bests))
                (list (assq-ref best 'min) (assq-ref best 'max)))
    (test-equal "n is 3" 3 (assq-ref best 'n))
    (test-assert "the sample standard deviation"
      (let* ((m (/ (apply + bests) 3))
             (sd (sqrt (/ (apply + (map (lambda (x) (* (- x m) (- x m))) bests)) 2))))
        (< (abs (- sd (assq-ref best 'sd))) 1e-12)))
    (test-equal "the distance's spread is over the best individuals' distances" 3 (assq-ref (assq-ref table 'distance) 'n))
    (test-equal "the generation rows: 0, 1 and the last, 2" '(0 1 2) (map car (assq-ref table 'generations)))
    (test-equal "runs with the same settings but the seed: nothing differs" '() (assq-ref table 'differing))
    (test-assert "the table printed names each run and the summary"
      (and (every (lambda (d) (string-contains text d)) dirs)
           (string-contains text "over 3 runs") (string-contains text "median")
           (string-contains text (format #f "~,4f" (quantile bests 0.5)))))
    (test-equal "#:port #f prints nothing" ""
                (with-output-to-string (lambda () (compare-runs dirs #:port #f)))))
  (let* ((other (run-dir 4 10))
         (table (compare-runs (cons (car other) dirs) #:port #f)))
    (test-equal "a run with another pop is named with the values that differ" '((pop 10 8)) (assq-ref table 'differing)))
  (test-raises "an empty list" 'evomotion-usage-error (compare-runs '()))
  (test-assert "a directory without stats.tsv: the error names compare-runs and stats.tsv"
    (let ((m (message-of (lambda () (compare-runs (list (temp-file "none")))))))
      (and m (string-contains m "compare-runs") (string-contains m "stats.tsv"))))
  (test-raises "#:every 0" 'evomotion-usage-error (compare-runs dirs #:every 0))
  (let ((r (run-command (string-append (evomotion-binary) " --compare " (string-join dirs " ") " 2>&1"))))
    (test-equal "evomotion --compare DIR...: status 0" 0 (car r))
    (test-assert "prints the table" (and (string-contains (cdr r) "over 3 runs") (string-contains (cdr r) (car dirs)))))
  (test-equal "evomotion --compare without a directory: usage, status 2" 2
              (car (run-command (string-append (evomotion-binary) " --compare 2>&1")))))

(test-group "evomotion --resume"
  ;; A run cut short: its checkpoints up to generation 0 copied to a new run directory;
  ;; --resume on that directory must finish it exactly as the run it came from ended.
  (let* ((source (car runs))
         (cut (temp-file "cut"))
         (kept (last (checkpoint-files (string-append (car source) "/checkpoints")))))
    (mkdir cut)
    (mkdir (string-append cut "/checkpoints"))
    (copy-file kept (string-append cut "/checkpoints/" (basename kept)))
    (test-equal "the oldest kept checkpoint is generation 0" "checkpoint-000000.scm" (basename kept))
    (let ((r (run-command (string-append (evomotion-binary) " --resume " cut " --threads 2 2>&1"))))
      (test-equal "status 0" 0 (car r))
      (test-assert "says where it resumed from and where the results go"
        (and (string-contains (cdr r) (string-append cut "/checkpoints"))
             (string-contains (cdr r) (format #f "its results go to ~a" cut))))
      (test-equal "the resumed run's best.gp is the uninterrupted run's, byte for byte"
                  (slurp (string-append (car source) "/best.gp")) (slurp (string-append cut "/best.gp")))
      (test-equal "and so is its stats.tsv"
                  (slurp (string-append (car source) "/stats.tsv")) (slurp (string-append cut "/stats.tsv")))))
  (let* ((source (cadr runs)) (out (temp-file "elsewhere")))
    (let ((r (run-command (string-append (evomotion-binary) " --resume " (car source) "/checkpoints --out " out
                                         " --generations 4 2>&1"))))
      (test-equal "a checkpoint directory and --out, extended to 4 generations: status 0" 0 (car r))
      (test-equal "stats.tsv in --out has 4 generations" 5
                  (length (filter (lambda (l) (not (string-null? l)))
                                  (string-split (slurp (string-append out "/stats.tsv")) #\newline))))))
  (let ((custom (temp-file "custom"))
        (script (temp-file "register.scm")))
    (mkdir custom)
    (quietly (lambda ()
               ;; make-task #:name registers it in this process only, not in the evomotion run below.
               (evolve (make-task #:name 'unregistered-walk #:max-steps 80) #:pop 6 #:generations 2
                       #:seed 9 #:threads 1 #:progress #f #:checkpoint (string-append custom "/checkpoints"))))
    (call-with-output-file script
      (lambda (p) (write '(make-task #:name 'unregistered-walk #:max-steps 80) p)))
    (let ((r (run-command (string-append (evomotion-binary) " --resume " custom " --generations 3 2>&1"))))
      (test-equal "a task that is not registered: status 1" 1 (car r))
      (test-assert "the error names the task and says to register it"
        (and (string-contains (cdr r) "unregistered-walk") (string-contains (cdr r) "register-task!"))))
    (let ((r (run-command (string-append (evomotion-binary) " --resume " custom " --load " script
                                         " --generations 3 2>&1"))))
      (test-equal "--load FILE registers it first: status 0" 0 (car r))
      (test-assert "the run went on to generation 2" (string-contains (cdr r) "resumed at generation 2"))))
  (let ((r (run-command (string-append (evomotion-binary) " --resume " (temp-file "nothing") " 2>&1"))))
    (test-equal "a directory without checkpoints: status 2" 2 (car r))
    (test-assert "says there is nothing to resume" (string-contains (cdr r) "nothing to resume")))
  (test-equal "--generations 0: status 2" 2
              (car (run-command (string-append (evomotion-binary) " --resume " (car dirs) " --generations 0 2>&1"))))
  (test-equal "--load of a missing file: status 2" 2
              (car (run-command (string-append (evomotion-binary) " --resume " (car dirs) " --load /nonexistent.scm 2>&1")))))

(test-exit "compare")
