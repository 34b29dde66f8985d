;;; (evomotion progress): what evolve shows while it runs: the bar of a generation's
;;; simulations, one progress line per generation (with a sparkline of the best fitness), and
;;; the hook that shows each generation's best in the live window (#:view), which
;;; (evomotion viewer) installs: the loop calls it, it knows nothing of GL.
(define-module (evomotion progress)
  #:use-module (evomotion plots)
  #:use-module (evomotion primitives)
  #:use-module (srfi srfi-1)
  #:use-module (ice-9 format)
  #:export (progress-bar
            eta
            progress-line
            generation-view
            set-generation-view!))

(define %generation-view #f)

(define (generation-view)
  "The procedure (VIEW BEST TASK GENERATION FITNESS TERMS) that shows a generation's best
controller for #:view #t, or #f if none is installed."
  %generation-view)

(define (set-generation-view! proc)
  "Install PROC, a procedure (VIEW BEST TASK GENERATION FITNESS TERMS), as the generation view
(done by (evomotion viewer) when it is loaded)."
  (set! %generation-view proc))

(define (progress-bar port)
  "A progress procedure (DONE TOTAL) drawing a bar of the generation's simulations on PORT, or
#f when PORT is not a terminal."
  (and (false-if-exception (isatty? port))
       (lambda (done total)
         (let* ((width 30) (filled (if (zero? total) width (quotient (* width done) total))))
           (format port "\r  simulating [~a~a] ~a/~a runs" (make-string filled #\#)
                   (make-string (- width filled) #\space) done total)
           (when (= done total) (format port "\r~a\r" (make-string (+ width 40) #\space)))
           (force-output port)))))

(define (eta g first generations begun)
  "Seconds left, estimated from the time since BEGUN (when generation FIRST started) over the
generations FIRST..G done in this call; #f after the last generation."
  (let ((done (+ 1 (- g first))) (left (- generations g 1)))
    (and (> left 0)
         (* left (/ (- (get-internal-real-time) begun) 1.0 internal-time-units-per-second done)))))

(define (duration seconds)
  "SECONDS as 42s, 3m05s or 1h02m."
  (let ((s (inexact->exact (round seconds))))
    (cond ((< s 60) (format #f "~as" s))
          ((< s 3600) (format #f "~am~2,'0ds" (quotient s 60) (remainder s 60)))
          (else (format #f "~ah~2,'0dm" (quotient s 3600) (quotient (remainder s 3600) 60))))))

(define (best-sparkline history port)
  "A sparkline of the best fitness over the last 20 generations of HISTORY: block characters
on a UTF-8 PORT, their ASCII look-alikes otherwise."
  (let ((s (sparkline (map (lambda (e) (assq-ref e 'best)) history) #:width 20)))
    (if (string-ci=? (or (port-encoding port) "") "UTF-8")
        s
        (string-map (lambda (c)
                      (let ((i (string-index "\u2581\u2582\u2583\u2584\u2585\u2586\u2587\u2588" c)))
                        (if i (string-ref "_.,-=+*#" i) c)))
                    s))))

(define (style-points-note entry history)
  "A note when the best fitness fell from the previous generation while the best's distance
did not (so the style points' phase, which grew, lowered it), else \"\"."
  (let ((previous (and (> (length history) 1) (list-ref history (- (length history) 2)))))
    (if (and previous
             (< (assq-ref entry 'best) (assq-ref previous 'best))
             (> (assq-ref entry 'phase) (assq-ref previous 'phase))
             (or (not (assq-ref entry 'distance)) (not (assq-ref previous 'distance))
                 (>= (assq-ref entry 'distance) (assq-ref previous 'distance))))
        (format #f "  (fell: style points phase in, phase ~,2f)" (assq-ref entry 'phase))
        "")))

(define (terminal-columns port)
  "The width of the terminal PORT writes to, or #f when it is not a terminal (a log file or
a pipe keeps whole lines)."
  (false-if-exception
   (and (isatty? port) (%terminal-columns (fileno port)))))

(define (fit-segments segments width)
  "The text of SEGMENTS, a list of (PRIORITY . TEXT) in display order, joined; when WIDTH is a
number, the segments of lowest priority (the largest PRIORITY first, the later one among
equals) are left out until the line is at most WIDTH - 1 columns (a line that fills the
terminal's last column wraps on some terminals). Priority 0 is never left out."
  (define (joined segs) (string-concatenate (map cdr segs)))
  (let loop ((segs segments))
    (if (or (not width) (<= (string-length (joined segs)) (- width 1)))
        (joined segs)
        (let* ((worst (fold (lambda (s best) (if (and (> (car s) 0) (or (not best) (>= (car s) (car best)))) s best))
                            #f segs)))
          (if worst (loop (delete worst segs eq?)) (joined segs))))))

(define* (progress-line entry history seconds port generations eta #:key (width (terminal-columns port))
                        (summary #f))
  "Print the progress line of one generation of GENERATIONS: the best's phased fitness, its
distance (m and body lengths) and steps, the mean, size and distinct count, the time and the
estimated time left (ETA seconds, or #f), a note when the style points lowered the best, and
a sparkline of the best fitness. #:summary, a string (the task's summary of the best run:
make-task #:summary), replaces the distance and steps. On a terminal the line fits its width (#:width; #f: no
limit): the sparkline goes first, then the distinct count, the size, the mean, the note, the
body lengths and steps, the time; the generation and the best stay."
  (define (seg p fmt . args) (cons p (apply format #f fmt args)))
  (let* ((distance (assq-ref entry 'distance))
         (segments
          (list (seg 0 "gen ~3d/~a" (assq-ref entry 'generation) generations)
                (seg 0 "  best ~9,4f" (assq-ref entry 'best))
                (cond (summary (seg 2 "  ~a" summary))
                      (distance (seg 2 "  ~,2f m" distance))
                      (else (cons 9 "")))
                (if (and distance (not summary))
                    (seg 5 " (~,1f body lengths) ~a steps" (assq-ref entry 'body-lengths) (assq-ref entry 'steps))
                    (cons 9 ""))
                (seg 6 "  mean ~9,4f" (assq-ref entry 'mean))
                (seg 7 "  size ~6,1f" (assq-ref entry 'mean-size))
                (seg 8 "  distinct ~4d" (assq-ref entry 'distinct))
                (if (zero? (assq-ref entry 'invalid)) (cons 9 "") (seg 3 "  invalid ~a" (assq-ref entry 'invalid)))
                (seg 4 "  ~,2fs" seconds)
                (if eta (seg 3 "  ~a left" (duration eta)) (cons 9 ""))
                (let ((note (style-points-note entry history))) (cons (if (string-null? note) 9 5) note))
                (seg 10 "  ~a" (best-sparkline history port)))))
    (display (fit-segments segments width) port)
    (newline port))
  (force-output port))
