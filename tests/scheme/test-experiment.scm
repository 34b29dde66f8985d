;;; The thesis's XML formats from Scheme and `evomotion --config FILE.xml --out DIR'.
(use-modules (srfi srfi-64) (srfi srfi-1) (evomotion) (harness))

(test-begin "experiment")

(define config-file (string-append (dirname (dirname (data-file "x"))) "/../examples/thesis-config.xml"))

(test-group "read-thesis-config"
  (let ((c (read-thesis-config config-file)))
    (test-equal 5 (assq-ref c 'generations))
    (test-equal 10 (assq-ref c 'population))
    (test-equal 2 (assq-ref c 'tournament))
    (test-equal 'size (assq-ref c 'limit))
    (test-equal '(+ - * / abs iflz) (assq-ref c 'operators))
    (test-equal 2500 (assq-ref c 'max-steps))
    (let ((task (config->task c)))
      (test-equal '(+ - * / abs iflz) (operator-set-names (task-operators task)))
      (test-equal 2500 (task-max-steps task))))
  (let ((c (condition-of (lambda () (read-thesis-config (data-file "thesis-config-garbled.xml"))))))
    (test-assert "the scan's garbled text is malformed XML" (evomotion-parse-error? c))
    (test-equal "reported at its line" 7 (parse-error-line c))))

(test-group "appendix B controllers"
  (let* ((c (random-controller walk-task #:seed 5))
         (file (temp-file "c.xml")))
    (write-controller-xml c file)
    (test-assert "round trip" (controller=? c (read-controller-xml file))))
  (test-assert "the thesis's own controller example loads"
    (controller? (let ((c #f)) (with-output-to-string (lambda () (set! c (read-controller-xml (data-file "thesis-controller.xml"))))) c))))

(test-group "--config"
  (let* ((out (temp-file "config-run"))
         (r (run-command (string-append (evomotion-binary) " --config " config-file " --out " out " 2>&1"))))
    (test-equal 0 (car r))
    (test-assert (string-contains (cdr r) "gen   4"))
    (for-each (lambda (f) (test-assert f (file-exists? (string-append out "/" f))))
              '("best.gp" "best.xml" "best.bvh" "stats.tsv" "checkpoints/checkpoint-000004.scm"))
    (let ((gp (read-controller (string-append out "/best.gp"))))
      (test-assert "best.xml holds best.gp's controller"
        (controller=? gp (read-controller-xml (string-append out "/best.xml") #:task (config->task (read-thesis-config config-file))))))
    (let ((settings (assq-ref (checkpoint-header (string-append out "/checkpoints/checkpoint-000004.scm")) 'settings)))
      (test-equal "--config breeds with thesis-breeding: Koza's whole-child policy" 'koza-child
        (assq-ref settings 'oversize))
      (test-equal "mutation per child of crossover" 'child (assq-ref settings 'mutation-scope))
      (test-equal "the buffer a share of the current size" 'current (assq-ref settings 'buffer-of))
      (test-equal "the config's own tournament wins" 2 (assq-ref settings 'tournament)))
    (let ((again (run-command (string-append (evomotion-binary) " --config " config-file " --out " out " --resume 2>&1"))))
      (test-equal "--resume of a finished run" 0 (car again))))
  (let* ((out (temp-file "config-short"))
         (run (lambda (extra) (run-command (string-append (evomotion-binary) " --config " config-file " --out " out extra " 2>&1")))))
    (test-equal "a run started with --generations 2" 0 (car (run " --generations 2")))
    (let ((r (run " --resume")))
      (test-equal "resumes with --resume alone (its own 2 generations; it used to be refused: generations 5 (checkpoint: 2))"
        0 (car r))
      (test-assert "and says the run's generations" (string-contains (cdr r) "population 10, 2 generations")))
    (let ((r (run " --resume --generations 4")))
      (test-equal "a larger --generations extends it" 0 (car r))
      (test-assert "to generation 3" (file-exists? (string-append out "/checkpoints/checkpoint-000003.scm")))
      (test-equal "stats.tsv has its 4 generations" 5
        (length (filter (lambda (l) (not (string-null? l)))
                        (string-split (call-with-input-file (string-append out "/stats.tsv") (@ (ice-9 textual-ports) get-string-all)) #\newline))))))
  (test-group "resume of a --config run from Scheme, in a fresh process"
    (let* ((full (temp-file "config-full"))
           (cut (temp-file "config-cut")))
      (test-equal 0 (car (run-command (string-append (evomotion-binary) " --config " config-file " --out " full " 2>&1"))))
      (mkdir cut)
      (copy-file (string-append full "/checkpoints/checkpoint-000002.scm") (string-append cut "/checkpoint-000002.scm"))
      (let* ((script (temp-file "resume-config.scm"))
             (r (begin
                  (call-with-output-file script
                    (lambda (port)
                      (write `(begin (use-modules (evomotion))
                                     (resume ,cut #:out ,(string-append cut "/out") #:progress #f))
                             port)))
                  (run-command (string-append (evomotion-binary) " " script " 2>&1")))))
        (test-equal "(resume DIR) finds config-task (it said: config-task is not registered)" 0 (car r))
        (test-equal "and ends as the uninterrupted run"
          (call-with-input-file (string-append full "/stats.tsv") (@ (ice-9 textual-ports) get-string-all))
          (call-with-input-file (string-append cut "/out/stats.tsv") (@ (ice-9 textual-ports) get-string-all))))))
  (test-equal "missing --out" 2
    (car (run-command (string-append (evomotion-binary) " --config " config-file " 2>/dev/null")))))

(test-exit "experiment")
