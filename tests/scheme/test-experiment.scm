;;; The thesis's XML formats from Scheme and `evomotion --config FILE.xml --out DIR'.
(use-modules (srfi srfi-64) (evomotion) (harness))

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
  (test-equal "missing --out" 2
    (car (run-command (string-append (evomotion-binary) " --config " config-file " 2>/dev/null")))))

(test-exit "experiment")
