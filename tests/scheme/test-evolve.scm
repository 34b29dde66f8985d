;;; evolve: determinism, checkpoints and resume, fitness errors and NaN, seeds, interrupts,
;;; output files, expression tasks.
(use-modules (srfi srfi-64) (srfi srfi-1) (ice-9 textual-ports) (ice-9 binary-ports) (evomotion) (evomotion primitives) (harness) (ice-9 threads))

(test-begin "evolve")

(define task (task-with walk-task #:max-steps 200))

(define (quiet thunk)
  "THUNK's value, with its output captured; returns (VALUE . OUTPUT)."
  (let* ((value #f)
         (output (with-output-to-string (lambda () (set! value (thunk))))))
    (cons value output)))

(define* (run #:key (seed 3) (threads 1) (generations 4) (checkpoint #f) (on-generation #f) (pop 24)
              (task task) (seeds '()))
  (car (quiet (lambda ()
                (evolve task #:pop pop #:generations generations #:seed seed #:threads threads
                        #:checkpoint checkpoint #:on-generation on-generation #:seeds seeds)))))

(define (same-result? a b)
  (and (equal? (result-history a) (result-history b))
       (string=? (controller->string (result-best a)) (controller->string (result-best b)))
       (equal? (result-fitness a) (result-fitness b))))

(define one-thread (run #:threads 1))

(test-group "results"
  (test-assert (result? one-thread))
  (test-assert (result-complete? one-thread))
  (test-assert (not (result-interrupted? one-thread)))
  (test-equal 3 (result-generation one-thread))
  (test-equal '(0 1 2 3) (map (lambda (e) (assq-ref e 'generation)) (result-history one-thread)))
  (test-equal 24 (vector-length (result-population one-thread)))
  (test-equal "the best's fitness is the last entry's best"
    (assq-ref (last (result-history one-thread)) 'best) (result-best-fitness one-thread))
  (test-equal "and is the maximum of the last generation"
    (apply max (vector->list (result-fitness one-thread))) (result-best-fitness one-thread))
  (test-equal "it is the default fitness of its run at the last phase"
    (result-best-fitness one-thread)
    (default-fitness (simulate (result-best one-thread) task) (gritz-phase 3 4)))
  (test-assert (run=? (result-best-run one-thread) (simulate (result-best one-thread) task)))
  (test-equal "the best carries its metadata" 3 (assq-ref (controller-meta (result-best one-thread)) 'generation))
  (let ((entry (car (result-history one-thread))))
    (test-equal '(generation best mean median mean-size distinct invalid phase best-index best-size best-introns limit
                  oversized
                  distance body-lengths steps terms)
      (map car entry))
    (let* ((last-entry (last (result-history one-thread)))
           (run (result-best-run one-thread))
           (d (- (vector-ref (run-final-position run) 2) (vector-ref (run-start-position run) 2))))
      (test-equal "the best's distance along +Z" d (assq-ref last-entry 'distance))
      (test-equal "in body lengths" (/ d (run-body-height run)) (assq-ref last-entry 'body-lengths))
      (test-equal "and its steps" (run-steps run) (assq-ref last-entry 'steps)))
    (test-equal "phase 0 in generation 0" 0.0 (assq-ref entry 'phase))
    (test-equal '(failed height axis direction early-exit) (map car (assq-ref entry 'terms)))
    (test-assert (<= (assq-ref entry 'distinct) 24))
    (test-assert (>= (assq-ref entry 'best) (assq-ref entry 'mean)))))

(test-group "determinism"
  (test-assert "threads 1 and 2 give the same run" (same-result? one-thread (run #:threads 2)))
  (test-assert "another seed gives another run" (not (same-result? one-thread (run #:seed 4)))))

(test-group "dynamic size limit (Silva & Costa) and the intron report"
  (define (dyn . args)
    (car (quiet (lambda () (apply evolve task #:pop 24 #:seed 3 #:threads 1 #:limit 'dynamic
                                  #:dynamic-min 8 args)))))
  (let* ((r (dyn #:generations 5))
         (history (result-history r))
         (max-genome (lambda (c) (apply max (map (lambda (d) (genome-size (controller-genome c d)))
                                               (controller-dofs c))))))
    (test-equal "generation 0 is drawn under #:max-size" 200 (assq-ref (car history) 'limit))
    (test-assert "later generations are bred under the dynamic limit, at least #:dynamic-min"
      (every (lambda (e) (<= 8 (assq-ref e 'limit) 200)) (cdr history)))
    (test-assert "it follows the best: below the fixed limit here"
      (any (lambda (e) (< (assq-ref e 'limit) 200)) (cdr history)))
    (test-assert "every genome of the last generation fits its limit with the 10% buffer"
      (every (lambda (c) (<= (max-genome c) (floor (* 1.1 (assq-ref (last history) 'limit)))))
             (vector->list (result-population r))))
    (test-assert "a fixed-limit run records its limit in every generation"
      (every (lambda (e) (= 200 (assq-ref e 'limit))) (result-history (run #:generations 2))))
    (test-assert "best-introns is a share"
      (every (lambda (e) (<= 0 (assq-ref e 'best-introns) 1)) history))
    (test-equal "and is the simplifier's share of the best controller"
      (controller-intron-share (result-best r)) (assq-ref (last history) 'best-introns))
    (test-equal "best-size is the best controller's node count"
      (apply + (map (lambda (d) (genome-size (controller-genome (result-best r) d))) (controller-dofs (result-best r))))
      (assq-ref (last history) 'best-size))
    (let* ((dir (temp-file "dynamic"))
           (stopped (dyn #:generations 5 #:checkpoint dir
                         #:on-generation (lambda (e) (and (= (assq-ref e 'generation) 1) 'stop))))
           (resumed (car (quiet (lambda () (resume dir))))))
      (test-assert "resume continues the dynamic limit exactly" (same-result? r resumed))))
  (test-equal "an unknown #:limit is refused" 'evomotion-usage-error
    (car (condition-of (lambda () (evolve task #:pop 4 #:generations 1 #:limit 'elastic)))))
  (test-equal "a bad #:dynamic-min is refused" 'evomotion-usage-error
    (car (condition-of (lambda () (evolve task #:pop 4 #:generations 1 #:limit 'dynamic #:dynamic-min 0))))))

(test-group "thesis-breeding"
  (let* ((r (car (quiet (lambda () (evolve (task-with thesis-walk-task #:max-steps 100) #:breeding thesis-breeding
                                           #:pop 16 #:generations 2 #:threads 1)))))
         (s (result-settings r)))
    (test-equal 'koza-child (assq-ref s 'oversize))
    (test-equal 'child (assq-ref s 'mutation-scope))
    (test-equal 'current (assq-ref s 'buffer-of))
    (test-equal 10 (assq-ref s 'tournament)))
  (let ((s (result-settings (car (quiet (lambda () (evolve task #:breeding thesis-breeding #:oversize 'regenerate
                                                           #:pop 16 #:generations 1 #:threads 1)))))))
    (test-equal "a keyword given beside #:breeding wins" 'regenerate (assq-ref s 'oversize))
    (test-equal "and the preset fills the rest" 'child (assq-ref s 'mutation-scope)))
  (test-equal "the defaults are not recorded (older checkpoints read the same)" #f
    (assq 'mutation-scope (result-settings one-thread)))
  (let* ((dir (temp-file "oversized-checkpoints"))
         (r (car (quiet (lambda () (evolve task #:breeding thesis-breeding #:max-size 12 #:init-min 4
                                           #:crossover-dofs 'all #:pop 24 #:generations 4 #:threads 1
                                           #:checkpoint dir #:keep 10)))))
         (oversized (map (lambda (e) (assq-ref e 'oversized)) (result-history r)))
         ;; generation g's children bred again from checkpoint g - 1, counted from %breed's origins
         (again (map (lambda (file)
                       (let* ((cp (read-checkpoint file (lambda (text) (%string->controller text (task-operators task) file))))
                              (g (checkpoint-ref cp 'generation)))
                         (call-with-values
                             (lambda () (%breed 1 g (checkpoint-ref cp 'population) (checkpoint-ref cp 'fitness)
                                                (filter (lambda (e) (memq (car e) (breed-option-names)))
                                                        (result-settings r))))
                           (lambda (next counts origins)
                             (cons (+ g 1) (count (lambda (o) (> (vector-ref o 5) 0)) (vector->list origins)))))))
                     (checkpoint-files dir))))
    (test-equal "no child is bred into generation 0" 0 (car oversized))
    (test-equal "each generation's oversized children are those %breed repaired ('koza-child: copied)"
      (map (lambda (g) (list-ref oversized g)) '(1 2 3))
      (map (lambda (g) (assv-ref again g)) '(1 2 3)))
    (test-assert "and under a limit of 12 nodes there are some" (> (apply + oversized) 0)))
  (test-raises "an unknown key in #:breeding" 'evomotion-usage-error
    (evolve task #:breeding '((popsize . 3)) #:pop 4 #:generations 1))
  (test-raises "#:breeding not an alist" 'evomotion-usage-error (evolve task #:breeding 5 #:pop 4 #:generations 1))
  (test-raises "a bad #:mutation-scope" 'evomotion-usage-error
    (evolve task #:mutation-scope 'dof #:pop 4 #:generations 1))
  (test-raises "a bad #:buffer-of" 'evomotion-usage-error (evolve task #:buffer-of 'max #:pop 4 #:generations 1))
  (let* ((dir (temp-file "thesis-breeding-checkpoints"))
         (t (task-with thesis-walk-task #:max-steps 100))
         (go (lambda (stop)
               (car (quiet (lambda () (evolve t #:breeding thesis-breeding #:pop 16 #:generations 3 #:threads 1
                                              #:seed 4 #:checkpoint dir #:overwrite #t
                                              #:on-generation (lambda (e) (and (= (assq-ref e 'generation) stop) 'stop))))))))
         (whole (go 99)))
    (go 1)
    (test-assert "a resumed thesis-breeding run ends as the uninterrupted one"
      (same-result? whole (car (quiet (lambda () (resume dir #:task t #:threads 1))))))))

(test-group "crossover granularity"
  (let ((all (car (quiet (lambda () (evolve task #:crossover-dofs 6 #:pop 12 #:generations 3 #:threads 1)))))
        (default (car (quiet (lambda () (evolve task #:pop 12 #:generations 3 #:threads 1))))))
    (test-assert "k = the DOFs (6) is the default, bit for bit" (same-result? all default))
    (test-equal "#:crossover-dofs 6 is recorded; 'all, the default, is not" '(6 #f)
      (list (assq-ref (result-settings all) 'crossover-dofs) (assq 'crossover-dofs (result-settings default)))))
  (let* ((go (lambda (threads)
               (car (quiet (lambda () (evolve task #:crossover-dofs 1 #:crossover-point 'uniform #:pop 12
                                              #:generations 3 #:threads threads))))))
         (one (go 1)))
    (test-assert "k = 1, uniform points: the same run at 1 and 2 threads" (same-result? one (go 2)))
    (test-equal "and both are recorded" '(1 uniform)
      (map (lambda (k) (assq-ref (result-settings one) k)) '(crossover-dofs crossover-point))))
  (let* ((dir (temp-file "crossover-dofs-checkpoints"))
         (go (lambda (stop)
               (car (quiet (lambda () (evolve task #:crossover-dofs 2 #:pop 12 #:generations 4 #:threads 1
                                              #:checkpoint dir #:overwrite #t
                                              #:on-generation (lambda (e) (and (= (assq-ref e 'generation) stop) 'stop))))))))
         (whole (go 99)))
    (go 1)
    (test-assert "a resumed k = 2 run ends as the uninterrupted one"
      (same-result? whole (car (quiet (lambda () (resume dir #:threads 1)))))))
  (for-each (lambda (bad)
              (let ((c (condition-of (lambda () (apply evolve task #:pop 4 #:generations 1 bad)))))
                (test-equal (format #f "~s is refused" bad) '(evomotion-usage-error "evolve") (list (car c) (cadr c)))))
            '((#:crossover-dofs 0) (#:crossover-dofs 7) (#:crossover-dofs 1.5) (#:crossover-dofs some)
              (#:crossover-point middle)))
  (test-assert "the error names the task's DOF count"
    (string-contains (condition-text (condition-of (lambda () (evolve task #:pop 4 #:generations 1 #:crossover-dofs 9))))
                     "[1, 6]")))

(test-group "evolve takes the breeding options from the table"
  (let ((defaults (car (quiet (lambda () (evolve task #:pop 6 #:generations 1 #:threads 1 #:progress #f)))))
        (given (car (quiet (lambda ()
                             (apply evolve task #:pop 6 #:generations 1 #:threads 1 #:progress #f
                                    (append-map (lambda (k) (list (symbol->keyword k) (breed-option-default k)))
                                                (breed-option-names))))))))
    (test-assert "every option of the table is a keyword; each at its default is the default run"
      (same-result? defaults given))
    (test-equal "and records the same settings" (result-settings defaults) (result-settings given))
    (test-equal "a run's settings record the options the table says, in its order"
      (filter (lambda (k) (memq (breed-option-recorded k) '(always))) (breed-option-names))
      (filter (lambda (k) (memq k (breed-option-names))) (map car (result-settings defaults)))))
  (let ((r (car (quiet (lambda () (evolve task #:pop 6 #:generations 1 #:threads 1 #:progress #f
                                          #:mutation-scope 'child #:islands 2 #:migrants 1))))))
    (test-equal "a when-changed option not at its default is recorded" 'child (assq-ref (result-settings r) 'mutation-scope))
    (test-equal "and the island options with #:islands 2" '(2 1 5 ring)
      (map (lambda (k) (assq-ref (result-settings r) k)) '(islands migrants migration-every topology))))
  (let ((m (condition-text (condition-of (lambda () (evolve task #:no-such-option 1))))))
    (test-assert "an unknown keyword lists evolve's own and the table's"
      (every (lambda (k) (string-contains m (format #f "~s" (symbol->keyword k))))
             (cons 'pop (breed-option-names)))))
  (let ((c (condition-of (lambda () (evolve task #:pop 4 #:generations 1 #:init-max 101)))))
    (test-equal "a range is the table's, checked once: #:init-max 101 is refused by evolve"
      '(evomotion-usage-error "evolve") (list (car c) (cadr c)))
    (test-assert "saying what it accepts (the table's [init-min, 100], not 998)"
      (string-contains (condition-text c) "init-max must be in [init-min, 100]")))
  (test-assert "a value of the wrong shape is named with what was given"
    (string-contains (condition-text (condition-of (lambda () (evolve task #:pop 4 #:generations 1 #:tournament 3.5))))
                     "breeding option tournament must be an integer, not 3.5"))
  (test-assert "a #:breeding preset's value is checked the same way"
    (string-contains (condition-text (condition-of (lambda () (evolve task #:pop 4 #:breeding '((tournament . 0))))))
                     "tournament must be in [1, 1048576]"))
  (test-equal "a keyword wins over #:breeding's value, which wins over the default" '(3 5 0.9)
    (let ((settings (result-settings (car (quiet (lambda () (evolve task #:pop 6 #:generations 1 #:threads 1 #:progress #f
                                                                    #:tournament 3
                                                                    #:breeding '((tournament . 5) (elitism . 5)))))))))
      (map (lambda (k) (assq-ref settings k)) '(tournament elitism crossover)))))

(test-group "#:on-generation with the population"
  (let* ((sizes '())
         (r (run #:on-generation (lambda (entry population)
                                                   (set! sizes (cons (vector-length population) sizes))
                                                   #f))))
    (test-equal "a two-argument hook also gets each generation's population" '(24 24 24 24) sizes)
    (test-assert "and the run is the same" (same-result? r one-thread))))

(test-group "checkpoints and resume"
  (let* ((dir-a (temp-file "straight"))
         (dir-b (temp-file "stopped"))
         (straight (run #:generations 6 #:checkpoint dir-a #:threads 2))
         (stopped (run #:generations 6 #:checkpoint dir-b
                       #:on-generation (lambda (e) (and (= (assq-ref e 'generation) 2) 'stop))))
         (resumed (car (quiet (lambda () (resume dir-b))))))
    (test-assert "stopped after generation 2" (and (not (result-complete? stopped)) (= 2 (result-generation stopped))))
    (test-equal "the last 3 checkpoints are kept"
      '("checkpoint-000005.scm" "checkpoint-000004.scm" "checkpoint-000003.scm")
      (map basename (checkpoint-files dir-a)))
    (test-assert "6 straight = 3, resume, 3 more (history, best text, fitness)" (same-result? straight resumed))
    (test-assert (result-complete? resumed))
    ;; Corrupt the newest checkpoint of the stopped run: resume says so and uses the previous.
    (let* ((files (checkpoint-files dir-a))
           (newest (car files))
           (text (call-with-input-file newest get-string-all)))
      (call-with-output-file newest (lambda (port) (display (substring text 0 200) port)))
      (let ((again (quiet (lambda () (resume dir-a)))))
        (test-assert "says it cannot use the newest" (string-contains (cdr again) "cannot use"))
        (test-assert "and names the previous" (string-contains (cdr again) "checkpoint-000004.scm"))
        (test-assert "and still ends as the straight run" (same-result? straight (car again)))))
    (test-equal "an empty directory" 'evomotion-usage-error
      (car (condition-of (lambda () (resume (temp-file "nothing"))))))))

(test-group "a checkpoint is written while the next generation runs"
  ;; The #:on-generation hook of generation 0 puts a plain file where the checkpoint directory
  ;; was: the write of checkpoint 0 (in its own thread) fails, and evolve raises that error
  ;; (when it starts the next write or returns), naming the file; nothing is lost silently.
  (let* ((dir (temp-file "unwritable"))
         (c (condition-of
             (lambda ()
               (run #:generations 3 #:checkpoint dir
                    #:on-generation (lambda (e)
                                      (when (= (assq-ref e 'generation) 0)
                                        (rename-file dir (string-append dir ".moved"))
                                        (call-with-output-file dir (lambda (p) (display "x" p))))
                                      #f))))))
    (test-equal "an evomotion-error" 'evomotion-error (and c (car c)))
    (test-assert "naming the checkpoint it could not write"
      (and c (string-contains (format #f "~a" (cdr c)) "checkpoint-000000.scm")))))

(test-group "the background checkpoint writer"
  (let* ((w ((@ (evomotion checkpoints) make-checkpoint-writer)))
         (start! (@ (evomotion checkpoints) checkpoint-writer-start!))
         (await! (@ (evomotion checkpoints) checkpoint-writer-await!))
         (close! (@ (evomotion checkpoints) checkpoint-writer-close!))
         (threads '()))
    (start! w (lambda () (usleep 20000) (set! threads (cons (current-thread) threads))))
    (start! w (lambda () (set! threads (cons (current-thread) threads))))  ; waits for the first
    (await! w)
    (test-assert "both jobs ran, on one thread that is not the caller's"
      (and (= 2 (length threads)) (eq? (car threads) (cadr threads)) (not (eq? (car threads) (current-thread)))))
    (start! w (lambda () (throw 'writer-test 1)))
    (test-equal "a job's error is raised by the next await" 'writer-test (car (condition-of (lambda () (await! w)))))
    (test-assert "and only once" (begin (await! w) #t))
    (start! w (lambda () (error "disk full")))
    (let ((text (call-with-output-string (lambda (port) (with-error-to-port port (lambda () (close! w)))))))
      (test-assert "closing reports a failed job on the error port instead of raising"
        (string-contains text "disk full")))
    (test-equal "a closed writer refuses a job rather than hang" 'evomotion-usage-error
      (car (condition-of (lambda () (start! w (lambda () #t))))))))

(test-group "interrupts"
  (let* ((dir (temp-file "interrupted"))
         (out (quiet (lambda ()
                       (evolve task #:pop 24 #:generations 5 #:seed 3 #:threads 1 #:checkpoint dir
                               #:on-generation (lambda (e) (when (= (assq-ref e 'generation) 1) (interrupt-evolution)) #f)))))
         (r (car out)))
    (test-assert (result-interrupted? r))
    (test-equal "stops at the next boundary" 1 (result-generation r))
    (test-assert (string-contains (cdr out) "interrupted"))
    (test-equal "the checkpoint is kept" "checkpoint-000001.scm" (basename (car (checkpoint-files dir))))
    (test-assert "resuming it ends as an uninterrupted run"
      (same-result? (run #:generations 5) (car (quiet (lambda () (resume dir))))))))

(test-group "fitness errors and NaN"
  (let* ((calls 0)
         (bad (task-with task #:fitness (lambda (r p) (set! calls (+ calls 1))
                                          (if (and (> p 0) (= calls 30)) (error "boom") 1.0))))
         (dir (temp-file "errors"))
         (c (condition-of (lambda () (run #:task bad #:checkpoint dir)))))
    (test-assert "an evomotion-error" (evomotion-error? c))
    (test-assert (fitness-error? c))
    (test-equal "in generation 1" 1 (fitness-error-generation c))
    (test-equal "of individual 5 (the 30th call)" 5 (fitness-error-index c))
    (test-assert "the message names the individual"
      (string-contains (evomotion-error-message c) "individual 5 of generation 1"))
    (test-assert "and the cause" (string-contains (evomotion-error-message c) "boom"))
    (test-equal "the checkpoint of generation 0 is intact" '("checkpoint-000000.scm")
      (map basename (checkpoint-files dir))))
  (let* ((weird (task-with task #:style-points '()
                           ;; by the run's hash, so the mix does not depend on the physics
                           #:fitness (lambda (r p)
                                       (case (modulo (run-trajectory-hash r) 3)
                                         ((0) +nan.0) ((1) 'not-a-number) (else (run-min-up r))))))
         (out (quiet (lambda () (evolve weird #:pop 24 #:generations 2 #:seed 3 #:threads 1))))
         (r (car out))
         (entry (car (result-history r))))
    (test-assert "NaN and non-numbers are reported" (string-contains (cdr out) "not a finite real"))
    (test-assert "and counted" (> (assq-ref entry 'invalid) 0))
    (test-assert "they count as the worst" (every (lambda (f) (or (inf? f) (<= f 1.0))) (vector->list (result-fitness r))))
    (test-assert "the best is a finite number" (and (real? (result-best-fitness r)) (finite? (result-best-fitness r))))))

(test-group "+inf.0, -inf.0, NaN and non-numbers are never the best"
  ;; Individual k of each generation scores by k mod 5: +nan.0, +inf.0, -inf.0, a symbol, or a
  ;; finite number (run-min-up). +inf.0 would win any comparison if it were kept.
  (let* ((calls 0)
         (odd (task-with task #:style-points '()
                         #:fitness (lambda (r p)
                                     (let ((k (modulo calls 5)))
                                       (set! calls (+ calls 1))
                                       (case k
                                         ((0) +nan.0) ((1) +inf.0) ((2) -inf.0) ((3) 'not-a-number)
                                         (else (run-min-up r)))))))
         (out (quiet (lambda () (evolve odd #:pop 25 #:generations 2 #:seed 4 #:threads 1))))
         (r (car out))
         (entry (car (result-history r))))
    (test-equal "every invalid value is counted in generation 0" 20 (assq-ref entry 'invalid))
    (test-assert "and reported" (string-contains (cdr out) "not a finite real"))
    (test-assert "the best fitness is finite" (finite? (result-best-fitness r)))
    (test-equal "it is the largest finite fitness of the last generation"
      (apply max (filter finite? (vector->list (result-fitness r))))
      (result-best-fitness r))
    (test-assert "all the others count as the worst"
      (= 20 (count (lambda (f) (eqv? f -inf.0)) (vector->list (result-fitness r)))))))

(test-group "seeds"
  (let* ((seed (make-controller (map (lambda (d) (cons d (string->genome "0.25"))) (creature-dofs (sims-creature)))))
         (r (run #:seeds (list seed) #:generations 1)))
    (test-assert "a seed enters generation 0 at index 0" (controller=? seed (vector-ref (result-population r) 0))))
  ;; sims-walker.gp uses the thesis's operators, a subset of walk-task's (which add sin, cos).
  (let* ((walker (read-controller (data-file "sims-walker.gp")))
         (r (run #:seeds (list walker) #:generations 1)))
    (test-assert "a seed over a subset of the task's operators is accepted"
      (operator-set=? (task-operators task) (controller-operators (vector-ref (result-population r) 0))))
    (test-equal "and enters with its genomes unchanged"
      (map (lambda (d) (genome->string (controller-genome walker d))) (controller-dofs walker))
      (map (lambda (d) (genome->string (controller-genome (vector-ref (result-population r) 0) d)))
           (controller-dofs walker))))
  (let* ((sine (make-controller (map (lambda (d) (cons d (string->genome "(sin time)"))) (creature-dofs (sims-creature)))))
         (c (condition-of (lambda () (run #:task (task-with thesis-walk-task #:max-steps 100) #:seeds (list sine))))))
    (test-equal "a seed using a primitive the task lacks is refused" 'evomotion-usage-error (car c))
    (test-assert "naming it and both sets"
      (let ((m (evomotion-error-message c)))
        (and (string-contains m "uses (sin)") (string-contains m "(+ - * / abs iflz > < sin cos)")
             (string-contains m "the task's (+ - * / abs iflz)")))))
  (test-equal "a seed for another creature" 'evomotion-usage-error
    (car (condition-of (lambda () (run #:seeds (list (make-controller `((hip . ,(string->genome "1"))) #:creature 'expression))))))))

(test-group "cache"
  (let ((ev (%make-evaluator (task-def task) 2))
        (pop (list->vector (map (lambda (i) (random-controller task #:seed 1 #:index (quotient i 2))) (iota 10)))))
    (let ((records (%evaluate ev pop #f)))
      (test-equal "clones are simulated once" 5 (assq-ref (%evaluator-stats ev) 'simulated))
      (test-assert (run=? (vector-ref records 0) (vector-ref records 1)))
      (%evaluate ev pop #f)
      (test-equal "records are kept for the next generation" 5 (assq-ref (%evaluator-stats ev) 'simulated))
      (test-assert "and are the same records" (run=? (vector-ref records 2) (simulate (vector-ref pop 2) task)))
      (test-equal "the backend is the thread pool" "2 threads" (assq-ref (%evaluator-stats ev) 'backend))
      (test-equal "5 clones, then all 10 from the cache" 15 (assq-ref (%evaluator-stats ev) 'hits))
      (let ((progress '()))
        (%evaluate ev (list->vector (map (lambda (i) (random-controller task #:seed 9 #:index i)) (iota 6)))
                   (lambda (done total) (set! progress (cons (cons done total) progress))))
        (test-assert "progress is reported as jobs finish, ending with all of them"
          (and (pair? progress) (equal? (car progress) '(6 . 6))
               (let loop ((p (reverse progress)) (last 0))
                 (or (null? p) (and (> (caar p) last) (loop (cdr p) (caar p)))))))))))

(test-group "records handed on as they arrive"
  (let* ((ev (%make-evaluator (task-def task) 2))
         (old (list->vector (map (lambda (i) (random-controller task #:seed 3 #:index i)) (iota 4))))
         (_ (%evaluate ev old #f))
         ;; An elite from the last call first, then new ones and a clone.
         (fresh (map (lambda (i) (random-controller task #:seed 4 #:index i)) (iota 12)))
         (pop (list->vector (append (list (vector-ref old 1)) fresh (list (car fresh)))))
         (calls '())
         (seen-final #t)
         (records (%evaluate ev pop #f
                             (lambda (start end records)
                               (set! calls (cons (cons start end) calls))
                               ;; every entry handed on is a record already, and the later ones not yet
                               (do ((i start (+ i 1))) ((= i end))
                                 (unless (run-record? (vector-ref records i)) (set! seen-final #f))))))
         (calls (reverse calls)))
    (test-assert "in order, each index once, ending with the population size"
      (and (pair? calls) (= 0 (caar calls)) (= (vector-length pop) (cdr (last calls)))
           (let loop ((c calls))
             (or (null? (cdr c)) (and (= (cdar c) (caadr c)) (< (caar c) (cdar c)) (loop (cdr c)))))))
    (test-assert "the entries handed on are records" seen-final)
    (test-assert "the records are the ones a plain call gives"
      (let ((plain (%evaluate (%make-evaluator (task-def task) 1) pop #f)))
        (every (lambda (i) (run=? (vector-ref records i) (vector-ref plain i))) (iota (vector-length pop)))))
    (test-equal "a READY that is not a procedure is refused" 'wrong-type-arg
      (car (condition-of (lambda () (%evaluate ev pop #f 'no)))))
    (let ((c (condition-of (lambda () (%evaluate ev (list->vector fresh) #f (lambda (start end records) (throw 'ready-test start)))))))
      (test-equal "an error in READY comes out as itself" 'ready-test (car c))
      (test-assert "and the evaluator still works afterwards" (vector? (%evaluate ev pop #f))))))

(test-group "the profile's trace of episodes, in the order they were handed out"
  ;; thesis-walk-task's early exits give these episodes different lengths (300 300 300 200)
  (let* ((task (task-with thesis-walk-task #:max-steps 300))
         (ev (%make-evaluator (task-def task) 2))
         (old (list->vector (map (lambda (i) (random-controller task #:seed 5 #:index i)) (iota 3))))
         (fresh (map (lambda (i) (random-controller task #:seed 12 #:index i)) (iota 4)))
         ;; a cached one first, then new ones with a clone of the second between them
         (pop (list->vector (append (list (vector-ref old 2)) fresh (list (cadr fresh))))))
    (%evaluate ev old #f)
    (%profile-start!)
    (let ((records (%evaluate ev pop #f)))
      (%profile-stop!)
      (test-equal "one batch, the steps of its 4 simulated episodes in population order"
        (list (list->vector (map (lambda (i) (run-steps (vector-ref records i))) '(1 2 3 4))))
        (%profile-batches))
      (test-assert "which differ" (> (length (delete-duplicates (vector->list (car (%profile-batches))))) 1))
      (test-equal "a new profile forgets it" '() (begin (%profile-start!) (%profile-stop!) (%profile-batches))))))

(test-group "output files"
  (let* ((dir (temp-file "out"))
         (r (car (quiet (lambda () (evolve task #:pop 16 #:generations 2 #:seed 2 #:threads 1 #:out dir))))))
    (test-assert (controller=? (result-best r) (read-controller (string-append dir "/best.gp"))))
    (test-assert (file-exists? (string-append dir "/best.bvh")))
    (let ((lines (string-split (string-trim-right (call-with-input-file (string-append dir "/stats.tsv") get-string-all))
                               #\newline)))
      (test-equal "a header and one row per generation" 3 (length lines))
      (test-equal "generation" (car (string-split (car lines) #\tab))))
    (test-assert "the fitness plot, as SVG" (string-prefix? "<?xml" (call-with-input-file (string-append dir "/fitness.svg")
                                                                     get-string-all)))
    (when (zero? (system "command -v rsvg-convert > /dev/null"))
      (test-equal "and as PNG" '(137 80 78 71)   ; the PNG signature: \x89 P N G
        (call-with-input-file (string-append dir "/fitness.png")
          (lambda (p) (list (get-u8 p) (get-u8 p) (get-u8 p) (get-u8 p))) #:binary #t)))
    (let ((back (read-stats (string-append dir "/stats.tsv"))))
      (test-equal "read-stats reads stats.tsv back: every column as written"
        (map (lambda (e) (map (lambda (c) (assq-ref e c))
                              '(generation best mean median mean-size distinct invalid phase best-size limit
                                distance body-lengths steps)))
             (result-history r))
        (map (lambda (e) (map (lambda (c) (assq-ref e c))
                              '(generation best mean median mean-size distinct invalid phase best-size limit
                                distance body-lengths steps)))
             back))
      (test-equal "and the terms" (map (lambda (e) (assq-ref e 'terms)) (result-history r))
        (map (lambda (e) (assq-ref e 'terms)) back)))
    (test-equal "a malformed stats.tsv is a parse error" 'evomotion-parse-error
      (let ((bad (temp-file "bad-stats.tsv")))
        (call-with-output-file bad (lambda (p) (display "generation\tbest\n0\n" p)))
        (car (condition-of (lambda () (read-stats bad))))))))

(test-group "replay: a best.gp of a task-with variant reproduces its fitness"
  (let* ((dir (temp-file "replay"))
         (variant (task-with walk-task #:max-steps 250 #:friction 0.8 #:trace '(time (pos y root))))
         (r (car (quiet (lambda () (evolve variant #:pop 10 #:generations 3 #:seed 2 #:threads 1 #:out dir)))))
         (meta (controller-meta (read-controller (string-append dir "/best.gp")))))
    (test-equal "the file records the phase of its generation" (gritz-phase 2 3) (assq-ref meta 'phase))
    (test-equal "and the settings that differ from walk-task's, and always the friction model"
      '((max-steps 250) (friction 0.8) (friction-model coulomb) (trace ("time" "(pos y root)")))
      (assq-ref meta 'task-settings))
    (call-with-values (lambda () (replay (string-append dir "/best.gp")))
      (lambda (fitness run)
        (test-eqv "replay gives the stored fitness exactly" (result-best-fitness r) fitness)
        (test-eqv "and the fitness in the file" (assq-ref meta 'fitness) fitness)
        (test-assert "and the same run" (run=? run (result-best-run r)))))
    (test-equal "controller-task rebuilds the variant's settings"
      (task-settings variant) (task-settings (controller-task (read-controller (string-append dir "/best.gp")))))
    (test-equal "an unregistered task is a usage error naming it" 'evomotion-usage-error
      (let ((file (temp-file "unregistered.gp")))
        (write-controller (result-best r) file #:meta '((task . no-such-task)))
        (car (condition-of (lambda () (replay file))))))))

(test-group "files that do not record their friction model ran on force-limit"
  ;; stand-task and track-task took Coulomb friction on 2026-12-18; a best.gp or checkpoint
  ;; written before then records no friction-model and must replay as it ran.
  (let* ((c (random-controller stand-task #:seed 1))
         (with-meta (lambda (meta)  ; C written with META as a best.gp would be, and read back
                      (let ((file (temp-file "friction.gp")))
                        (write-controller c file #:meta meta)
                        (read-controller file))))
         (model (lambda (meta)
                  (assq-ref (task-settings (controller-task (with-meta meta))) 'friction-model))))
    (test-eq "stand-task's own model is coulomb" 'coulomb (assq-ref (task-settings stand-task) 'friction-model))
    (test-eq "a file naming stand-task, no settings: force-limit" 'force-limit (model '((task . stand-task))))
    (test-eq "with other settings but no model: force-limit" 'force-limit
      (model '((task . stand-task) (task-settings (max-steps 100)))))
    (test-eq "a file recording coulomb: coulomb" 'coulomb
      (model '((task . stand-task) (task-settings (friction-model coulomb)))))
    (test-eq "a controller without metadata takes the task as it is" 'coulomb
      (assq-ref (task-settings (controller-task (with-meta '()) #:task stand-task)) 'friction-model))
    (test-equal "stored-task-settings fills in only what is absent"
      '((max-steps . 100) (friction-model . force-limit)) (stored-task-settings '((max-steps . 100))))
    (test-equal '((friction-model . coulomb)) (stored-task-settings '((friction-model . coulomb)))))
  (let ((resolve (@@ (evomotion resume) resolve-task)))
    (test-eq "a checkpoint without the model resumes on force-limit" 'force-limit
      (assq-ref (task-settings (resolve #f '((task . stand-task) (task-settings (max-steps . 100))))) 'friction-model))
    (test-eq "one with it, on what it records" 'coulomb
      (assq-ref (task-settings (resolve #f '((task . stand-task) (task-settings (friction-model . coulomb)))))
                'friction-model)))
  (let* ((dir (temp-file "friction-record"))
         (r (quiet (lambda () (evolve (task-with stand-task #:max-steps 30) #:pop 4 #:generations 1 #:seed 1
                                      #:threads 1 #:out dir))))
         (meta (controller-meta (read-controller (string-append dir "/best.gp")))))
    (test-equal "evolve records stand-task's model though it is the task's own"
      '(friction-model coulomb) (assq 'friction-model (assq-ref meta 'task-settings)))
    (call-with-values (lambda () (replay (string-append dir "/best.gp")))
      (lambda (fitness run)
        (test-eqv "and the file replays to its fitness" (assq-ref meta 'fitness) fitness)))))

(test-group "a walk-task run from before the model was recorded replays and resumes on force-limit"
  ;; walk-task took Coulomb friction on 2026-12-24; its best.gp files and checkpoints from
  ;; before 2026-12-18 record no friction-model. Such a run is made here by writing one on the
  ;; force limit and deleting the model from its files (the checksum made again).
  (let* ((dir (temp-file "old-walk"))
         (cps (string-append dir "/checkpoints"))
         (old (task-with walk-task #:max-steps 120 #:friction-model 'force-limit))
         (r (car (quiet (lambda () (evolve old #:pop 8 #:generations 3 #:seed 4 #:threads 1
                                           #:checkpoint cps #:out dir)))))
         (strip (lambda (file)
                  (let* ((text (call-with-input-file file get-string-all))
                         (cut (lambda (s what)
                                (let ((i (string-contains s what)))
                                  (if i (string-append (substring s 0 i) (substring s (+ i (string-length what)))) s))))
                         (text (cut (cut text " (friction-model . force-limit)") " (friction-model force-limit)"))
                         (sum (string-contains text "(checksum ")))
                    (call-with-output-file file
                      (lambda (port)
                        (if sum
                            (let ((body (substring text 0 sum)))
                              (display body port)
                              (write `(checksum ,(%text-checksum body)) port)
                              (display (substring text (+ 1 (string-index text #\newline sum))) port)
                              (newline port))
                            (display text port))))))))
    (strip (string-append dir "/best.gp"))
    (test-assert "the stripped best.gp records no model"
      (not (string-contains (call-with-input-file (string-append dir "/best.gp") get-string-all) "friction-model")))
    (call-with-values (lambda () (replay (string-append dir "/best.gp")))
      (lambda (fitness run)
        (test-eqv "it replays to its recorded fitness" (result-best-fitness r) fitness)
        (test-assert "and its run" (run=? run (result-best-run r)))))
    (test-assert "on Coulomb friction it would not"
      (not (run=? (result-best-run r) (simulate (result-best r) (task-with walk-task #:max-steps 120)))))
    (for-each delete-file (cdr (checkpoint-files cps)))   ; keep generation 0's only
    (strip (car (checkpoint-files cps)))
    (test-assert "the stripped checkpoint records no model"
      (not (string-contains (call-with-input-file (car (checkpoint-files cps)) get-string-all) "friction-model")))
    (let ((again (car (quiet (lambda () (resume cps #:threads 2))))))
      (test-eqv "it resumes to the same best fitness" (result-best-fitness r) (result-best-fitness again))
      (test-equal "and the same best" (controller->string (result-best r)) (controller->string (result-best again))))))

(test-group "expression tasks"
  (let* ((points '(-1.0 -0.5 0.0 0.5 1.0))
         (square (make-expression-task #:inputs '(x) #:operators '(+ - *) #:constant-share 0
                                       #:fitness (lambda (c phase)
                                                   (- (apply + (map (lambda (x) (abs (- (genome-eval (controller-genome c 'f) (list x))
                                                                                        (* x x))))
                                                                    points))))))
         (r (car (quiet (lambda () (evolve square #:pop 100 #:generations 10 #:seed 1 #:max-size 30))))))
    (test-assert "finds x^2 exactly" (= 0 (result-best-fitness r)))))

(test-group "progress lines and #:view"
  (let* ((q (quiet (lambda ()
                     (with-error-to-string
                      (lambda ()
                        (unsetenv "DISPLAY")
                        (evolve task #:pop 12 #:generations 3 #:seed 2 #:threads 1 #:view #t))))))
         (lines (filter (lambda (l) (string-prefix? "gen " l)) (string-split (cdr q) #\newline))))
    (test-equal "one progress line per generation" 3 (length lines))
    (test-assert "each ends with a sparkline as long as the history so far"
      (every (lambda (line n)
               (let ((spark (last (string-split line #\space))))
                 (= n (string-length spark))))
             lines '(1 2 3)))
    (test-assert "without a display, #:view warns and the run still completes"
      (string-contains (car q) "no viewer")))
  ;; On a terminal the line fits its width, dropping the sparkline, counts and mean first.
  (let* ((line (@@ (evomotion progress) progress-line))
         (entry '((generation . 7) (best . 0.48341234) (distance . 12.25) (body-lengths . 6.1) (steps . 2500)
                  (mean . 0.1) (mean-size . 41.5) (distinct . 480) (invalid . 0) (phase . 0.5)))
         (history (map (lambda (g) `((generation . ,g) (best . ,(* 0.05 g)) (phase . 0.5) (distance . 1.0)))
                       (iota 20)))
         (history (append history (list entry)))
         (text (lambda (width)
                 (string-trim-right (call-with-output-string
                                     (lambda (p) (set-port-encoding! p "UTF-8")
                                       (line entry history 1.5 p 50 3723 #:width width)))))))
    (test-assert "with no width the whole line: distance, steps, mean, size, distinct, time left, sparkline"
      (let ((t (text #f)))
        (and (> (string-length t) 120)
             (every (lambda (s) (string-contains t s))
                    '("gen   7/50" "best    0.4834" "12.25 m (6.1 body lengths) 2500 steps" "mean" "size"
                      "distinct" "1.50s" "1h02m left")))))
    (test-assert "80 columns: at most 79 characters, generation, best, distance, time left kept"
      (let ((t (text 80)))
        (and (<= (string-length t) 79)
             (every (lambda (s) (string-contains t s)) '("gen   7/50" "best    0.4834" "12.25 m" "1h02m left"))
             (not (string-contains t "distinct")))))
    (test-assert "40 columns: the generation and the best at least"
      (let ((t (text 40)))
        (and (<= (string-length t) 39) (string-contains t "gen   7/50") (string-contains t "best    0.4834"))))
    (test-assert "#:summary replaces the distance and steps"
      (let ((t (string-trim-right (call-with-output-string
                                   (lambda (p) (line entry history 1.5 p 50 #f #:width #f #:summary "up 7/9 steps"))))))
        (and (string-contains t "best    0.4834  up 7/9 steps  mean") (not (string-contains t "body lengths")))))
    (test-equal "a log file (not a terminal) has no width" #f ((@@ (evomotion progress) terminal-columns)
                                                                (open-output-file "/dev/null")))))

(test-group "a task's summary in the progress line"
  (let* ((t (task-with stand-task #:max-steps 60))
         (text (with-output-to-string (lambda () (evolve t #:pop 4 #:generations 2 #:seed 1 #:threads 1))))
         (lines (filter (lambda (l) (string-prefix? "gen " l)) (string-split text #\newline))))
    (test-equal "stand-task: two progress lines" 2 (length lines))
    (test-assert "each says how long the best stayed up, what stand-fitness scores, not its distance"
      (every (lambda (l) (and (or (string-contains l "/60 steps, min up") (string-contains l "failed: "))
                              (not (string-contains l "body lengths"))))
             lines))
    (let* ((r (simulate (random-controller t #:seed 2) t)))
      (test-equal "stand-summary: the steps up of max-steps and the worst uprightness (or the failure)"
                  (if (run-failed? r)
                      (format #f "failed: ~a after ~a steps" (run-exit-reason r) (run-steps r))
                      (format #f "up ~a/60 steps, min up ~,2f" (run-steps r) (run-min-up r)))
                  (stand-summary r))))
  (test-raises "make-task #:summary must be a procedure" 'evomotion-usage-error (make-task #:summary 5))
  (test-raises "task-with too" 'evomotion-usage-error (task-with walk-task #:summary "x"))
  (test-assert "task-with keeps a task's summary" (eq? stand-summary (task-summary (task-with stand-task #:max-steps 10)))))

(test-exit "evolve")
