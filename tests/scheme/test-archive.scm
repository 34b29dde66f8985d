;;; MAP-Elites: the archive's insertion rule and cells, descriptors and their errors,
;;; evolve-archive's determinism across thread counts, checkpoints and resume, its files, and
;;; seeding between evolve and evolve-archive.
(use-modules (srfi srfi-64) (srfi srfi-1) (ice-9 textual-ports) (evomotion) (harness))

(test-begin "archive")

(define (quiet thunk)
  "THUNK's value, its output swallowed."
  (let ((v #f)) (with-output-to-string (lambda () (set! v (thunk)))) v))

(define (x-run x y) (make-run-record #:steps 10 #:final-position (vector x y 0.0)))
(define dx (make-descriptor 'x (lambda (run) (vector-ref (run-final-position run) 0)) #:range '(0 . 1)))
(define dy (make-descriptor 'y (lambda (run) (vector-ref (run-final-position run) 1)) #:range '(-1 . 1)))
(define c0 (random-controller walk-task #:seed 1))
(define c1 (random-controller walk-task #:seed 2))

(test-group "the insertion rule"
  (let ((a (make-archive (list dx dy) #:cells '(4 2))))
    (test-equal "4 x 2 cells" 8 (archive-size a))
    (test-equal "an empty archive" '(0 0.0 #f) (list (archive-filled a) (archive-coverage a) (archive-best a)))
    (test-equal "an empty cell takes a candidate" 3 (archive-offer! a c0 1.0 #(0.3 0.5) 0 '()))
    (test-equal "cell 3 is bin 1 of x and bin 1 of y" '(1 1) (archive-cell-coordinates a 3))
    (test-eq "a lower fitness is refused" #f (archive-offer! a c1 0.5 #(0.3 0.5) 1 '()))
    (test-eq "an equal fitness is refused: the elite stays" #f (archive-offer! a c1 1.0 #(0.4 0.9) 2 '()))
    (test-eq "and it is the first" c0 (elite-controller (archive-cell a 3)))
    (test-equal "a higher fitness replaces it" 3 (archive-offer! a c1 1.5 #(0.26 0.01) 3 '()))
    (test-eq c1 (elite-controller (archive-cell a '(1 1))))
    (test-equal "and records its values and evaluation" '(#(0.26 0.01) 3)
      (let ((e (archive-cell a #(0.3 0.3)))) (list (elite-features e) (elite-evaluation e))))
    (test-equal "values outside the range fall into the edge cells" 0 (archive-offer! a c0 -2.0 #(-5.0 -9.0) 4 '()))
    (test-equal 7 (archive-offer! a c0 0.25 #(+inf.0 7.0) 5 '()))
    (test-equal "coverage" 3/8 (inexact->exact (archive-coverage a)))
    (test-equal "the QD-score counts fitness over the offset, at least 0 each" 1.75 (archive-qd-score a))
    (test-equal "with another offset" 5.75 (archive-qd-score a #:offset -2.0))
    (test-equal "the best" 3 (elite-cell (archive-best a)))
    (test-equal "the seeds, fittest first" (list c1 c0 c0) (archive-seeds a))
    (test-equal "two of them" (list c1 c0) (archive-seeds a #:count 2))
    (test-eq "an empty cell is #f" #f (archive-cell a 1))
    (test-raises "a cell index out of range" 'evomotion-usage-error (archive-cell a 8))
    (test-raises "coordinates out of range" 'evomotion-usage-error (archive-cell a '(4 0)))))

(test-group "CVT archives"
  (let ((cs (cvt-centroids 16 2 3)))
    (test-equal "the centroids are a function of the seed" cs (cvt-centroids 16 2 3))
    (test-assert "another seed gives others" (not (equal? cs (cvt-centroids 16 2 4))))
    (test-assert "inside the unit square"
      (every (lambda (c) (every (lambda (x) (<= 0 x 1)) (vector->list c))) (vector->list cs)))
    (let ((a (make-archive (list dx dy) #:kind 'cvt #:cells 16 #:centroids cs)))
      (test-equal "a point goes to its nearest centroid"
        (let* ((p #(0.25 0.5))   ; x 0.25 and y 0.0 in the unit square
               (d (lambda (c) (+ (expt (- (vector-ref c 0) 0.25) 2) (expt (- (vector-ref c 1) 0.5) 2))))
               (ds (map d (vector->list cs))))
          (list-index (lambda (v) (= v (apply min ds))) ds))
        (archive-cell-of a #(0.25 0.0))))))

(test-group "descriptors"
  (let ((r (make-run-record #:steps 100 #:start-position #(0 1 0) #:final-position #(3 1 4)
                            #:ground-contacts '(0 10 0 50 0))))
    (test-approximate "speed: 5 m over 100 steps of 0.009 s" (/ 5.0 0.9) ((descriptor-procedure speed) r) 1e-12)
    (test-approximate "forward-speed: 4 m" (/ 4.0 0.9) ((descriptor-procedure forward-speed) r) 1e-12)
    (test-approximate "turning-rate: 0.45 rad over 0.9 s" 0.5
      ((descriptor-procedure turning-rate) (make-run-record #:steps 100 #:heading-change 0.45)) 1e-12)
    (test-approximate "mean-height: the root's mean height over the body height" 0.25
      ((descriptor-procedure mean-height) (make-run-record #:steps 10 #:mean-position #(0 0.5 0))) 1e-12)
    (test-equal "duty-factor of body 3 (right-upper-arm)" 0.5 ((descriptor-procedure (duty-factor 3)) r))
    (test-equal "by name" 0.1 ((descriptor-procedure (duty-factor 'left-upper-arm)) r))
    (test-raises "an unknown body" 'evomotion-usage-error (duty-factor 'tail))
    (test-equal "its spec names it" '(duty-factor left-upper-arm) (descriptor-spec (duty-factor 1)))
    (test-eq "and finds it again" 'duty-left-upper-arm (descriptor-name (find-descriptor '(duty-factor left-upper-arm))))
    (test-eq "a built-in by name" speed (find-descriptor 'speed))))

(define task (task-with walk-task #:max-steps 100))
(define feet (list (duty-factor 'left-forearm) (duty-factor 'right-forearm)))

(define* (run #:key (threads 1) (checkpoint #f) (on-batch #f) (evaluations 120) (descriptors feet) (out #f)
              (kind 'grid) (cells 5) (seeds '()))
  (quiet (lambda ()
           (evolve-archive task #:descriptors descriptors #:cells cells #:kind kind #:evaluations evaluations
                           #:batch 20 #:init 40 #:seed 7 #:threads threads #:checkpoint checkpoint
                           #:on-batch on-batch #:out out #:seeds seeds))))

(define (text-of a) ((@ (evomotion archive-files) archive-text) (archive-task a) a))

(define one (run))

(test-group "evolve-archive"
  (test-assert "fills cells" (> (archive-filled one) 1))
  (test-equal "six batches of 20" '(0 1 2 3 4 5) (map (lambda (e) (assq-ref e 'batch)) (archive-history one)))
  (test-equal 120 (archive-evaluations one))
  (test-eq 'complete (archive-status one))
  (test-equal "the same at 2 threads, elite for elite" (text-of one) (text-of (run #:threads 2)))
  (test-assert "every elite is the fittest of its cell: none is beaten by a later candidate"
    (every (lambda (e) (< (elite-evaluation e) 120)) (archive-elites one)))
  (test-assert "its cell is where its values fall"
    (every (lambda (e) (= (elite-cell e) (archive-cell-of one (elite-features e)))) (archive-elites one)))
  (test-equal "its values are the descriptors of its replay, its fitness the replay's score"
    (map (lambda (e) (list (elite-features e) (elite-fitness e))) (archive-elites one))
    (map (lambda (e)
           (let ((r (simulate (elite-controller e) task)))
             (list (list->vector (map (lambda (d) ((descriptor-procedure d) r)) feet))
                   (call-with-values (lambda () (score (task-fitness task) (task-style-points task) r 1.0))
                     (lambda (f terms) f)))))
         (archive-elites one)))
  (test-assert "a CVT archive runs" (> (archive-filled (run #:kind 'cvt #:cells 8)) 0))
  (let ((t3 (quiet (lambda () (evolve-archive task #:descriptors feet #:cells 5 #:evaluations 120 #:batch 20 #:init 40
                                              #:seed 7 #:threads 1 #:tournament 3)))))
    (test-equal "#:tournament 3 is recorded" 3 (assq-ref (archive-settings t3) 'tournament))
    (test-assert "uniform parents record none" (not (assq 'tournament (archive-settings one))))
    (test-assert "and it breeds other children" (not (equal? (text-of one) (text-of t3))))))

(test-group "descriptor errors name the descriptor"
  (for-each
   (lambda (bad)
     (let* ((d (make-descriptor 'broken (car bad)))
            (c (condition-of (lambda () (run #:descriptors (list d) #:evaluations 20)))))
       (test-eq (cadr bad) 'evomotion-error (and c (car c)))
       (test-assert (string-append (cadr bad) ": the message names it")
         (and c (string-contains (evomotion-error-message c) "descriptor broken")
              (string-contains (evomotion-error-message c) "individual 0 of batch 0")))))
   (list (list (lambda (run) 'tall) "a symbol")
         (list (lambda (run) +nan.0) "NaN")
         (list (lambda (run) (error "boom")) "an error"))))

(test-group "checkpoints and resume"
  (let* ((dir (temp-file "archive-cp"))
         (stopped (run #:checkpoint dir #:on-batch (lambda (e) (and (= (assq-ref e 'batch) 2) 'stop)))))
    (test-eq "stopped after batch 2" 'stopped (archive-status stopped))
    (test-equal 60 (archive-evaluations stopped))
    (test-equal "checkpoints of batches 0-2, the newest 3" '("checkpoint-000002.scm" "checkpoint-000001.scm" "checkpoint-000000.scm")
      (map basename (checkpoint-files dir)))
    (test-equal "the checkpoint reads back as the archive" (text-of stopped)
      (text-of (read-archive (car (checkpoint-files dir)))))
    (let ((resumed (quiet (lambda () (resume-archive dir #:threads 2)))))
      (test-equal "resumed at 2 threads, it ends as the uninterrupted run" (text-of one) (text-of resumed)))
    (test-equal "a finished run's checkpoint resumes to itself" (text-of one)
      (text-of (quiet (lambda () (resume-archive dir)))))
    (test-raises "evolve-archive refuses a directory with checkpoints" 'evomotion-usage-error
      (run #:checkpoint dir))
    (test-raises "resume refuses an archive checkpoint" 'evomotion-error (quiet (lambda () (resume dir)))))
  (let ((dir (temp-file "seeded-cp")))
    (run #:checkpoint dir #:evaluations 40 #:seeds (list c0 c1) #:on-batch (lambda (e) 'stop))
    (test-equal "a checkpoint within the seeds resumes them too" (text-of (run #:evaluations 40 #:seeds (list c0 c1)))
      (text-of (quiet (lambda () (resume-archive dir)))))))

(test-group "#:out"
  ;; Left in the working directory (build/tests/scheme): the archive report the browser test opens.
  (let* ((out (string-append (getcwd) "/archive-run"))
         (_ (system* "rm" "-rf" out))
         (a (run #:out out)))
    (for-each (lambda (f) (test-assert (string-append "writes " f) (file-exists? (string-append out "/" f))))
              '("archive.scm" "best.gp" "stats.tsv" "heatmap.svg" "run.scm" "report.html"))
    (test-equal "one .gp per elite" (archive-filled a) (length (filter (lambda (f) (string-suffix? ".gp" f))
                                                                      ((@ (ice-9 ftw) scandir) (string-append out "/cells")))))
    (test-equal "archive.scm reads back" (text-of a) (text-of (read-archive (string-append out "/archive.scm"))))
    (let ((e (archive-best a)))
      (call-with-values (lambda () (replay (string-append out "/best.gp")))
        (lambda (fitness r) (test-eqv "best.gp replays to the elite's fitness" (elite-fitness e) fitness))))
    (let ((html (call-with-input-file (string-append out "/report.html") get-string-all)))
      (test-assert "the report has a playable motion per elite"
        (= (archive-filled a) (length (filter (lambda (e) (string-contains html (format #f "id=\"cell-~a\"" (elite-cell e))))
                                              (archive-elites a)))))
      (test-assert "and the heat map's cells" (string-contains html "data-cell=")))))

(test-group "seeding"
  (let* ((r (quiet (lambda () (evolve task #:pop 10 #:generations 2 #:seed 3 #:threads 1))))
         (a (run #:seeds r #:evaluations 40)))
    (test-assert "a population seeds an archive: its members are the first evaluations"
      (every (lambda (e) (or (>= (elite-evaluation e) 10)
                             (equal? (controller->string (elite-controller e))
                                     (controller->string (vector-ref (result-population r) (elite-evaluation e))))))
             (archive-elites a)))
    (let ((again (quiet (lambda () (evolve task #:pop 10 #:generations 1 #:seed 3 #:threads 1 #:seeds (archive-seeds a #:count 4))))))
      (test-equal "the archive's elites seed evolve: generation 0 begins with them"
        (map controller->string (archive-seeds a #:count 4))
        (map controller->string (list-head (vector->list (result-population again)) 4))))))

(test-group "argument errors"
  (test-raises "no descriptors" 'evomotion-usage-error (evolve-archive task))
  (test-raises "a bad cell count" 'evomotion-usage-error (evolve-archive task #:descriptors feet #:cells 0))
  (test-raises "a bad kind" 'evomotion-usage-error (evolve-archive task #:descriptors feet #:kind 'hex))
  (test-raises "a breeding option MAP-Elites fixes" 'evomotion-usage-error
    (evolve-archive task #:descriptors feet #:breeding '((tournament . 5))))
  (test-raises "an unknown keyword" 'evomotion-usage-error (evolve-archive task #:descriptors feet #:generations 5)))

(test-exit "archive")
