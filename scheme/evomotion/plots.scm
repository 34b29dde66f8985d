;;; (evomotion plots): SVG plots of runs and sparklines (evo_plot; no GL, no window). The
;;; evolve loop uses them for its progress lines and output files; (evomotion viewer)
;;; re-exports them. See docs/viewer.md.
(define-module (evomotion plots)
  #:use-module (evomotion primitives)
  #:use-module (evomotion config)
  #:use-module (evomotion errors)
  #:use-module (srfi srfi-1)
  #:export (plot-history
            plot-series
            plot-run
            plot-runs
            sparkline))

;; The viewer primitives have their own init function (scheme/viewer_glue.cpp); define them
;; into (evomotion primitives) next to the others.
(eval-when (expand load eval)
  (save-module-excursion
   (lambda ()
     (set-current-module (resolve-module '(evomotion primitives)))
     (load-extension (or (getenv "EVOMOTION_EXTENSION") %evomotion-extension) "evomotion_init_viewer"))))

;;; Plots

(define (history-of result)
  "The history of RESULT (an evolve result, or already a list of history alists)."
  (if (list? result)
      result
      ;; Looked up at call time: (evomotion result) uses this module (write-result plots).
      ((module-ref (resolve-interface '(evomotion result)) 'result-history) result)))

(define*/checked (plot-history result file #:key (width 800) (height 500) (title "fitness history"))
  "Write an SVG plot of RESULT's history (an evolve result, or its result-history) to FILE:
best, mean and median fitness over the generations on top, mean genome size below."
  (let ((result? (module-ref (resolve-interface '(evomotion result)) 'result?)))
    (unless (or (list? result) (result? result))
      (raise-usage-error "plot-history" "the first argument must be an evolve result or its result-history, not ~s"
                         result)))
  (let* ((h (history-of result))
         (col (lambda (key) (map (lambda (e) (exact->inexact (or (assq-ref e key) 0))) h))))
    (when (null? h) (raise-usage-error "plot-history" "the history is empty"))
    (unless (every (lambda (e) (and (list? e) (every pair? e) (real? (assq-ref e 'generation)))) h)
      (raise-usage-error "plot-history" "the history must be a list of history entries (alists with a generation), not ~s"
                         result))
    (%plot-history file (map (lambda (e) (assq-ref e 'generation)) h) (col 'best) (col 'mean) (col 'median)
                   (col 'mean-size) width height title)))

(define*/checked (plot-series file xs series #:key (title "") (x-label "generation") (y-label "")
                      (width 800) (height 450))
  "Write an SVG line plot to FILE: each of SERIES, a list of (LABEL . YS), as one line over
XS, with its own colour and dash pattern and LABEL (a string or symbol) in the legend. XS
and each YS are lists or vectors of reals (exact numbers are converted), each YS as long as
XS; a non-finite y leaves a gap. At most 8 series; XS must be finite; the size at least
200 x 150. E.g. the best fitness of several runs over the generations."
  (%plot-series file xs series title x-label y-label width height))

(define (stats-of dir)
  "The history read back from DIR/stats.tsv (read-stats), with a clear error if it is missing."
  (let ((file (string-append dir "/stats.tsv")))
    (unless (file-exists? file)
      (raise-usage-error "plot-runs" "~a has no stats.tsv (is it a finished run's #:out directory?)" dir))
    ((eval 'read-stats (resolve-module '(evomotion report))) file)))

(define (svg->png svg png)
  "Convert the SVG file SVG to the PNG file PNG with rsvg-convert (librsvg2-bin), written to a
temporary name and renamed; #t, or #f with a warning on the error port when rsvg-convert is
missing or fails."
  (let* ((tmp (string-append png ".tmp"))
         (status (false-if-exception (system* "rsvg-convert" "-b" "white" "-o" tmp svg))))
    (cond ((and status (zero? (status:exit-val status)))
           (rename-file tmp png)
           #t)
          (else
           (when (file-exists? tmp) (delete-file tmp))
           (format (current-error-port) "warning: ~a not written: rsvg-convert (Debian package librsvg2-bin, tools/install-deps) ~a~%"
                   png (if status "failed" "is not installed"))
           #f))))

(define*/checked (plot-run dir #:key (file #f) (width 800) (height 500) (png #t))
  "Write the fitness plot of the finished run in DIR (its #:out directory) from DIR/stats.tsv,
as plot-history draws it, to #:file (default DIR/fitness.svg) and, with #:png #t (the
default), the same picture as a PNG beside it (fitness.png; needs rsvg-convert, else a
warning says it was not written); returns the SVG's file name."
  (require-argument "plot-run" (and (string? dir) (not (string-null? dir))) "the first argument must be a run directory" dir)
  (require-argument "plot-run" (or (not file) (string? file)) "#:file must be #f or a file name" file)
  (let ((file (or file (string-append dir "/fitness.svg"))))
    (plot-history (stats-of dir) file #:width width #:height height
                  #:title (string-append "fitness history: " (basename dir)))
    (when png
      (svg->png file (string-append (if (string-suffix? ".svg" file)
                                        (substring file 0 (- (string-length file) 4))
                                        file)
                                    ".png")))
    file))

(define*/checked (plot-runs dirs #:key (file #f) (width 800) (height 450))
  "Plot finished runs from their DIR/stats.tsv, for DIRS a list of #:out directories: one run
as plot-run does (default DIR/fitness.svg), several as their best fitness over the
generations on one plot, one line per run labelled with its directory (default runs.svg, at
most 8 runs). Returns the file name written. evomotion --plot DIR... calls this."
  (unless (and (list? dirs) (pair? dirs) (every string? dirs))
    (raise-usage-error "plot-runs" "needs a non-empty list of run directories, not ~s" dirs))
  (if (null? (cdr dirs))
      (plot-run (car dirs) #:file file)
      (let* ((histories (map stats-of dirs))
             (n (apply max (map length histories)))
             (xs (iota n))
             (series (map (lambda (dir h)
                            (cons (basename dir)
                                  (map (lambda (g)
                                         (if (< g (length h)) (exact->inexact (assq-ref (list-ref h g) 'best)) +nan.0))
                                       xs)))
                          dirs histories))
             (file (or file "runs.svg")))
        (when (> (length dirs) 8)
          (raise-usage-error "plot-runs" "at most 8 runs fit one plot, not ~a" (length dirs)))
        (plot-series file xs series #:title "best fitness" #:y-label "best fitness"
                     #:width width #:height height)
        file)))

(define*/checked (sparkline values #:key (width 0))
  "A string of block characters (\"▁\" to \"█\"), one per number in VALUES (a list or
vector), scaled between their minimum and maximum; non-finite values are spaces. With
#:width N only the last N values are drawn. E.g. for a progress line's best fitness."
  (require-argument "sparkline" (or (vector? values) (and (list? values) (every real? values)))
                    "the first argument must be a list or vector of reals" values)
  (%sparkline (if (vector? values) values (map exact->inexact values)) width))
