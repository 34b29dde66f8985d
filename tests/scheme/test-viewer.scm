;;; (evomotion viewer) without a display: sparklines, the history plot, and the clear error
;;; view, snapshot and record give when no display is set. (The GL paths are tested by
;;; test-viewer under xvfb-run.)
(use-modules (srfi srfi-64) (evomotion) (harness) (ice-9 textual-ports))

(test-begin "viewer")

(test-group "sparkline"
  (test-equal "\u2581\u2582\u2583\u2584\u2585\u2586\u2587\u2588" (sparkline '(0 1 2 3 4 5 6 7)))
  (test-equal "a vector, non-finite as a space" "\u2581 \u2588" (sparkline (vector 0.0 +nan.0 2.0)))
  (test-equal "the last #:width values" 2 (string-length (sparkline '(1 2 3) #:width 2))))

(test-group "plot-history"
  (let ((history (map (lambda (g)
                        `((generation . ,g) (best . ,(* 1.0 g)) (mean . 0.5) (median . 0.25)
                          (mean-size . ,(+ 10.0 g)) (terms . ())))
                      (iota 5)))
        (file "viewer-plot.svg"))
    (plot-history history file #:title "test")
    (let ((svg (call-with-input-file file get-string-all)))
      (test-assert "an SVG document" (string-prefix? "<?xml" svg))
      (test-assert "four series" (= 4 (length (filter (lambda (s) (string-prefix? "polyline" s))
                                                      (string-split svg #\<)))))
      (test-assert "the title" (string-contains svg ">test<")))
    (test-raises "an empty history" 'evomotion-usage-error (plot-history '() file))))

(test-group "plot-series"
  (let ((file "viewer-series.svg")
        (xs (iota 5)))
    (plot-series file xs `(("seed 1" . ,(map (lambda (x) (* x x)) xs))   ; exact numbers
                           (seed-2 . #(1.0 +nan.0 2.5 3.0 3.5)))          ; a symbol, a vector
                 #:title "runs" #:y-label "best")
    (let ((svg (call-with-input-file file get-string-all)))
      (test-assert "an SVG document" (string-prefix? "<?xml" svg))
      (test-assert "three lines (the NaN splits one)"
        (= 3 (length (filter (lambda (s) (string-prefix? "polyline" s)) (string-split svg #\<)))))
      (test-assert "the labels" (and (string-contains svg ">seed 1<") (string-contains svg ">seed-2<")))
      (test-assert "the title and axis labels"
        (and (string-contains svg ">runs<") (string-contains svg ">best<") (string-contains svg ">generation<"))))
    (test-raises "no series" 'evomotion-usage-error (plot-series file xs '()))
    (test-raises "a series of the wrong length" 'evomotion-usage-error (plot-series file xs '(("a" 1 2 3))))
    (test-raises "nine series" 'evomotion-usage-error
                 (plot-series file xs (map (lambda (i) (cons (number->string i) xs)) (iota 9))))
    (test-raises "too small" 'evomotion-usage-error (plot-series file xs `(("a" . ,xs)) #:width 100))
    (test-raises "a non-finite x" 'evomotion-usage-error
                 (plot-series file '(0 1 +inf.0) '(("a" 1 2 3))))))

(test-group "the overlay's caption"
  ;; An evolved best records the phase its generation was scored at: the overlay scores it
  ;; there, so it shows the fitness the log, the report and best.gp show, and says the phase.
  (let* ((task (task-with walk-task #:max-steps 150))
         (r (let ((v #f)) (with-output-to-string
                            (lambda () (set! v (evolve task #:pop 6 #:generations 3 #:seed 3 #:threads 1 #:progress #f))))
              v))
         (best (result-best r))
         (phase (assq-ref (controller-meta best) 'phase))
         (caption (@@ (evomotion viewer) caption))
         (c (caption best task)))
    (test-assert "the best of generation 2 records a phase below 1" (and (real? phase) (< 0 phase 1)))
    (test-equal "the caption's fitness is the run's best fitness" (result-best-fitness r) (list-ref c 2))
    (test-equal "and its note names that phase" (format #f "phase ~,3f" phase) (list-ref c 5))
    (test-equal "a controller without a phase is scored at phase 1, and says so" "phase 1.000"
                (list-ref (caption (random-controller task #:seed 4) task) 5))
    (test-equal "#:phase gives another" "phase 0.250" (list-ref (caption best task #:phase 0.25) 5))
    (test-equal "a given #:fitness has no note" "" (list-ref (caption best task #:fitness 1.5) 5))))

(test-group "no display"
  (let ((display (getenv "DISPLAY"))
        (task (task-with walk-task #:max-steps 20)))
    (unsetenv "DISPLAY")
    (unsetenv "WAYLAND_DISPLAY")
    (let ((c (random-controller task #:seed 1)))
      (test-equal "view raises an evomotion-error naming DISPLAY" #t
        (catch 'evomotion-error
          (lambda () (view c task) #f)
          (lambda (key subr message args . rest)
            (and (string-contains (apply format #f message args) "DISPLAY is not set") #t))))
      (test-raises "snapshot too" 'evomotion-error (snapshot c task "never.png"))
      (test-raises "record too" 'evomotion-error (record c task "never.mp4"))
      (test-equal "record says nothing of encoding before that error" ""
        (with-output-to-string (lambda () (catch #t (lambda () (record c task "never.mp4")) (lambda _ #f)))))
      (test-equal "show-now returns #f instead" #f
        (let ((shown #t))
          (with-error-to-string (lambda () (set! shown (show-now c task))))
          shown))
      (test-raises "view checks its arguments first" 'evomotion-usage-error (view 5 task)))
    (when display (setenv "DISPLAY" display))))

(test-exit "viewer")
