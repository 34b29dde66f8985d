;;; The island model (evolve #:islands, docs/evolution.md "Islands"): a pure function of the
;;; settings and the island count (the same files at 1 and 2 threads), migration seen in the
;;; lineage, checkpoints holding every island with a byte-identical resume, per-island stats,
;;; errors for bad settings before any work, and a single population unchanged.
(use-modules (srfi srfi-64) (srfi srfi-1) (ice-9 textual-ports) (evomotion) (evomotion primitives) (harness))

(test-begin "islands")

(define task (task-with walk-task #:max-steps 150))

(define (quiet thunk)
  "THUNK's value, its output swallowed."
  (let ((value #f))
    (with-output-to-string (lambda () (set! value (thunk))))
    value))

(define (file-text file) (call-with-input-file file get-string-all))

(define* (island-run #:key (threads 1) (islands 4) (topology 'ring) (generations 5) (checkpoint #f) (out #f)
                     (stop #f))
  (quiet (lambda ()
           (evolve task #:pop 24 #:generations generations #:seed 5 #:threads threads #:islands islands
                   #:migrants 2 #:migration-every 2 #:topology topology #:tournament 3
                   #:checkpoint checkpoint #:overwrite #t #:keep 10 #:out out
                   #:on-generation (and stop (lambda (e) (and (= (assq-ref e 'generation) stop) 'stop)))))))

(define (same-files? a b names)
  (every (lambda (name) (string=? (file-text (string-append a "/" name)) (file-text (string-append b "/" name))))
         names))

(test-group "a pure function of the settings and the island count"
  (let ((one (temp-file "islands-t1")) (two (temp-file "islands-t2")))
    (island-run #:threads 1 #:out one #:topology 'random)
    (island-run #:threads 2 #:out two #:topology 'random)
    (test-assert "1 and 2 threads: the same best.gp, stats.tsv and run settings"
      (same-files? one two '("best.gp" "best-ever.gp" "stats.tsv")))
    (let ((header (string-split (car (string-split (file-text (string-append one "/stats.tsv")) #\newline)) #\tab)))
      (test-assert "stats.tsv has each island's best and mean"
        (and (member "island-best" header) (member "island-mean" header))))
    (test-equal "read-stats reads them back as lists, one value per island" '(4 4)
      (let ((row (last (read-stats (string-append one "/stats.tsv")))))
        (map (lambda (k) (length (assq-ref row k))) '(island-best island-mean))))
    (test-assert "the report shows each island"
      (string-contains (file-text (string-append one "/report.html")) "island 3"))))

(test-group "per-island statistics and the settings recorded"
  (let* ((r (island-run #:generations 3))
         (last-entry (last (result-history r)))
         (fitness (result-fitness r)))
    (test-equal "one best per island" 4 (length (assq-ref last-entry 'island-best)))
    (test-equal "island j's best is the best of its slots"
      (map (lambda (j) (apply max (map (lambda (i) (vector-ref fitness (+ (* 6 j) i))) (iota 6)))) (iota 4))
      (assq-ref last-entry 'island-best))
    (test-equal "the overall best is the best island's" (apply max (assq-ref last-entry 'island-best))
      (assq-ref last-entry 'best))
    (test-equal "the island settings are recorded" '(4 2 2 ring)
      (map (lambda (k) (assq-ref (result-settings r) k)) '(islands migrants migration-every topology))))
  (let ((single (quiet (lambda () (evolve task #:pop 12 #:generations 2 #:seed 5 #:threads 1)))))
    (test-assert "a single population records none of them, nor island columns"
      (not (any (lambda (k) (assq k (result-settings single))) '(islands migrants migration-every topology))))
    (test-assert "and its history has no island entries"
      (not (any (lambda (e) (assq 'island-best e)) (result-history single))))
    (test-assert "#:islands 1 is the single population, bit for bit"
      (equal? (result-history single)
              (result-history (quiet (lambda () (evolve task #:pop 12 #:generations 2 #:seed 5 #:threads 1
                                                        #:islands 1 #:migrants 7 #:topology 'full))))))))

(test-group "migration: the generation after one has parents from other islands"
  (let* ((dir (temp-file "islands-migration"))
         (_ (island-run #:generations 4 #:checkpoint dir))
         (cp-file (lambda (g) (format #f "~a/checkpoint-~6,'0d.scm" dir g)))
         (breed-at (lambda (g)
                     (let ((cp (read-checkpoint (cp-file g) (lambda (text) (%string->controller text (task-operators task) "cp")))))
                       (call-with-values
                           (lambda () (%breed 5 g (checkpoint-ref cp 'population) (checkpoint-ref cp 'fitness)
                                              (filter (lambda (e) (memq (car e) (breed-option-names)))
                                                      (checkpoint-ref cp 'settings))))
                         (lambda (next counts origins) origins)))))
         (foreign (lambda (origins)
                    (count (lambda (i) (let ((p (vector-ref (vector-ref origins i) 1)))
                                         (and (>= p 0) (not (= (quotient p 6) (quotient i 6))))))
                           (iota 24)))))
    (test-equal "after generation 0 (1 is not a multiple of 2): every parent from the child's own island"
      0 (foreign (breed-at 0)))
    (test-assert "after generation 1 (2 is): some children descend from immigrants"
      (> (foreign (breed-at 1)) 0))))

(test-group "checkpoints hold every island; resume is exact"
  (let ((dir (temp-file "islands-resume")) (whole (temp-file "islands-whole")) (resumed (temp-file "islands-resumed")))
    (island-run #:generations 6 #:out whole #:topology 'random)
    (island-run #:generations 6 #:checkpoint dir #:stop 2 #:topology 'random)
    (let ((cp (read-checkpoint (format #f "~a/checkpoint-000002.scm" dir)
                               (lambda (text) (%string->controller text (task-operators task) "cp")))))
      (test-equal "a checkpoint holds all 24 individuals of the 4 islands" 24
        (vector-length (checkpoint-ref cp 'population))))
    (quiet (lambda () (resume dir #:threads 2 #:out resumed)))
    (test-assert "resumed (at another thread count): the uninterrupted run's best.gp, best-ever.gp and stats.tsv"
      (same-files? whole resumed '("best.gp" "best-ever.gp" "stats.tsv")))))

(test-group "bad settings: refused by evolve before any work"
  (for-each (lambda (case)
              (let ((c (condition-of (lambda () (apply evolve task #:pop 12 #:generations 1 #:threads 1 (car case))))))
                (test-equal (format #f "~s is refused by evolve" (car case)) '(evomotion-usage-error "evolve")
                  (and c (list (car c) (cadr c))))
                (test-assert (format #f "~s: the message says ~s" (car case) (cadr case))
                  (and c (string-contains (apply format #f (caddr c) (cadddr c)) (cadr case))))))
            ;; the table's one validation (interp's validate(BreedOptions)), and what relates
            ;; an option to the population
            '(((#:islands 0) "breeding options: islands must be in [1, 1048576]")
              ((#:islands 5) "#:islands must divide #:pop 12")
              ((#:islands 4 #:migrants 4) "#:migrants must be an integer in [0, 3] (the island population")
              ((#:islands 4 #:migrants 1 #:elitism 4) "#:elitism must be at most the island population 3")
              ((#:islands 2 #:topology star) "breeding option topology must be ring, random or full, not star")
              ((#:islands 2 #:migration-every 0) "breeding options: migration-every must be in [1, 1048576]")))
  (test-assert "the docstring names every island keyword"
    (every (lambda (k) (string-contains (procedure-documentation evolve) k))
           '("#:islands" "#:migrants" "#:migration-every" "#:topology"))))

(test-exit "islands")
