;;; (evomotion archive-report): an archive seen: its heat map (SVG, the cells coloured by
;;; fitness) and its report (report.html: the heat map, the coverage and QD-score curves, a table
;;; of the fittest elites and a 3D view in which each cell's controller plays when its cell or
;;; its row is clicked). One self-contained file, as the run report is (docs/archive.md).
(define-module (evomotion archive-report)
  #:use-module (evomotion primitives)
  #:use-module (evomotion config)
  #:use-module (evomotion errors)
  #:use-module (evomotion controllers)
  #:use-module (evomotion tasks)
  #:use-module (evomotion report)
  #:use-module (evomotion descriptors)
  #:use-module (evomotion archive)
  #:use-module (evomotion markup)
  #:use-module (srfi srfi-1)
  #:use-module (srfi srfi-43)
  #:use-module (ice-9 format)
  #:export (archive-heatmap-svg
            write-archive-report))

;; The run report's HTML helpers (internal to (evomotion report), not public procedures).
(define html (@@ (evomotion report) html))
(define table (@@ (evomotion report) table))
(define settings-rows (@@ (evomotion report) settings-rows))
(define read-text (@@ (evomotion report) read-text))
(define data-file (@@ (evomotion report) data-file))
(define three-scripts (@@ (evomotion report) three-scripts))
(define motion-view-html (@@ (evomotion report) motion-view-html))

;;; Colour

(define viridis
  ;; Eight stops of matplotlib's viridis, dark (low fitness) to yellow (high).
  '#((68 1 84) (70 50 126) (54 92 141) (39 127 142) (31 161 135) (74 193 109) (160 218 57) (253 231 37)))

(define (colour t)
  "The #RRGGBB of T in [0, 1] on viridis."
  (let* ((x (* (max 0.0 (min 1.0 t)) 7)) (i (min 6 (inexact->exact (floor x)))) (f (- x i))
         (a (vector-ref viridis i)) (b (vector-ref viridis (+ i 1))))
    (apply format #f "#~2,'0x~2,'0x~2,'0x"
           (map (lambda (p q) (inexact->exact (round (+ p (* f (- q p)))))) a b))))

(define (fitness-range a)
  "The lowest and highest elite fitness of A, as a pair (0 . 1 when empty or flat)."
  (let ((fs (map elite-fitness (archive-elites a))))
    (if (or (null? fs) (= (apply min fs) (apply max fs)))
        (let ((f (if (null? fs) 0.0 (car fs)))) (cons (- f 1.0) f))
        (cons (apply min fs) (apply max fs)))))

(define (elite-title a e)
  "The tooltip text of elite E."
  (format #f "cell ~a: fitness ~,4f~a; ~a" (elite-cell e) (elite-fitness e)
          (let ((d (elite-distance e))) (if d (format #f ", ~,2f m along +Z" d) ""))
          (string-join (map (lambda (d v) (format #f "~a ~,3f" (descriptor-name d) v))
                            (archive-descriptors a) (vector->list (elite-features e)))
                       ", ")))

(define xml markup)

;;; The heat map

(define (shown-elites a)
  "The elites the heat map draws, one per drawn cell: for a grid over more than two
descriptors, the fittest elite of each (first, second) bin pair."
  (if (and (eq? (archive-kind a) 'grid) (> (length (archive-shape a)) 2))
      (let ((best (make-hash-table)))
        (for-each (lambda (e)
                    (let* ((c (archive-cell-coordinates a (elite-cell e))) (key (list (car c) (cadr c)))
                           (old (hash-ref best key)))
                      (when (or (not old) (> (elite-fitness e) (elite-fitness old))) (hash-set! best key e))))
                  (archive-elites a))
        (hash-map->list (lambda (k e) e) best))
      (archive-elites a)))

(define* (archive-heatmap-svg a #:key (width 560) (height 460))
  "The heat map of archive A as SVG text: the first descriptor along x, the second along y (a
grid of more than two shows the fittest elite over the others), each filled cell coloured by
its elite's fitness (viridis, dark to light), empty cells grey; a CVT archive draws each
centroid. Each cell carries data-cell=\"INDEX\" and a title."
  (require-argument "archive-heatmap-svg" (archive? a) "the argument must be an archive" a)
  (let* ((ds (archive-descriptors a))
         (two? (> (length ds) 1))
         (left 70) (top 30) (right 90) (bottom 50)
         (pw (- width left right)) (ph (- height top bottom))
         (range (fitness-range a))
         (shade (lambda (e) (colour (/ (- (elite-fitness e) (car range)) (- (cdr range) (car range))))))
         (out (open-output-string)))
    (define (emit fmt . args) (display (apply format #f fmt args) out))
    (emit "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 ~a ~a\" width=\"~a\" height=\"~a\" class=\"heatmap\" font-family=\"sans-serif\" font-size=\"12\">"
          width height width height)
    (emit "<rect x=\"~a\" y=\"~a\" width=\"~a\" height=\"~a\" fill=\"#e4e4e4\"/>" left top pw ph)
    (case (archive-kind a)
      ((grid)
       (let* ((nx (car (archive-shape a))) (ny (if two? (cadr (archive-shape a)) 1))
              (cw (/ pw nx)) (ch (/ ph ny)))
         (for-each (lambda (e)
                     (let* ((c (archive-cell-coordinates a (elite-cell e)))
                            (i (car c)) (j (if two? (cadr c) 0)))
                       (emit "<rect data-cell=\"~a\" x=\"~,2f\" y=\"~,2f\" width=\"~,2f\" height=\"~,2f\" fill=\"~a\" stroke=\"#ffffff\" stroke-width=\"0.5\"><title>~a</title></rect>"
                             (elite-cell e) (+ left (* i cw)) (+ top (* (- ny j 1) ch)) cw ch (shade e) (xml (elite-title a e)))))
                   (shown-elites a))))
      ((cvt)
       (let ((r (max 2.0 (min 14.0 (/ (min pw ph) (* 1.6 (sqrt (archive-size a))))))))
         (vector-for-each
          (lambda (i c)
            (let ((e (vector-ref (archive-cells a) i))
                  (x (+ left (* pw (vector-ref c 0))))
                  (y (+ top (* ph (- 1 (if two? (vector-ref c 1) 0.5))))))
              (if e
                  (emit "<circle data-cell=\"~a\" cx=\"~,2f\" cy=\"~,2f\" r=\"~,2f\" fill=\"~a\"><title>~a</title></circle>"
                        i x y r (shade e) (xml (elite-title a e)))
                  (emit "<circle cx=\"~,2f\" cy=\"~,2f\" r=\"~,2f\" fill=\"none\" stroke=\"#b0b0b0\"/>" x y r))))
          (archive-centroids a)))))
    ;; axes
    (let ((dx (car ds)))
      (emit "<text x=\"~a\" y=\"~a\" text-anchor=\"start\">~,3g</text>" left (+ top ph 16) (car (descriptor-range dx)))
      (emit "<text x=\"~a\" y=\"~a\" text-anchor=\"end\">~,3g</text>" (+ left pw) (+ top ph 16) (cdr (descriptor-range dx)))
      (emit "<text x=\"~a\" y=\"~a\" text-anchor=\"middle\">~a</text>" (+ left (/ pw 2)) (+ top ph 36) (xml (descriptor-name dx))))
    (when two?
      (let ((dy (cadr ds)))
        (emit "<text x=\"~a\" y=\"~a\" text-anchor=\"end\">~,3g</text>" (- left 6) (+ top ph) (car (descriptor-range dy)))
        (emit "<text x=\"~a\" y=\"~a\" text-anchor=\"end\">~,3g</text>" (- left 6) (+ top 10) (cdr (descriptor-range dy)))
        (emit "<text transform=\"translate(~a ~a) rotate(-90)\" text-anchor=\"middle\">~a</text>" (- left 40) (+ top (/ ph 2)) (xml (descriptor-name dy)))))
    ;; the colour bar
    (let ((bx (+ left pw 24)) (steps 40))
      (do ((k 0 (+ k 1))) ((= k steps))
        (emit "<rect x=\"~a\" y=\"~,2f\" width=\"16\" height=\"~,2f\" fill=\"~a\"/>" bx (+ top (* (- steps k 1) (/ ph steps))) (/ ph steps)
              (colour (/ (+ k 0.5) steps))))
      (emit "<text x=\"~a\" y=\"~a\">~,3f</text>" (+ bx 20) (+ top 10) (cdr range))
      (emit "<text x=\"~a\" y=\"~a\">~,3f</text>" (+ bx 20) (+ top ph) (car range))
      (emit "<text x=\"~a\" y=\"~a\">fitness</text>" bx (- top 10)))
    (emit "<text x=\"~a\" y=\"18\">~a of ~a cells filled (~,1f%)</text>" left (archive-filled a) (archive-size a) (* 100 (archive-coverage a)))
    (emit "</svg>")
    (get-output-string out)))

;;; The report

(define* (write-archive-report a file #:key (threads #f) (fps 10) (motions 400))
  "Write the report of archive A (of evolve-archive: it names its task) to FILE: its summary,
heat map, curves and the #:motions fittest elites' motions (glTF at #:fps, inlined), each
played in the 3D view when its cell or its table row is clicked."
  (require-argument "write-archive-report" (archive? a) "the first argument must be an archive" a)
  (let* ((task (or (archive-task a) (raise-usage-error "write-archive-report" "the archive records no task")))
         (sim? (task-def task))
         (scripts (and sim? (three-scripts)))
         (ranked (sort (archive-elites a) (lambda (x y) (or (> (elite-fitness x) (elite-fitness y))
                                                           (and (= (elite-fitness x) (elite-fitness y)) (< (elite-cell x) (elite-cell y)))))))
         (played (if sim? (take ranked (min motions (length ranked))) '()))
         (glb (map (lambda (e) (cons (elite-cell e) (car (%gltf-base64 (elite-controller e) (task-def task) (exact->inexact fps)))))
                   played))
         (history (archive-history a))
         (evals (map (lambda (e) (exact->inexact (assq-ref e 'evaluations))) history))
         (best (archive-best a))
         (settings (archive-settings a))
         (label (if (task-name task) (symbol->string (task-name task)) "(unnamed task)")))
    (define (plot series title y)
      (string-append "<div class=\"plot\">" (%series-svg evals series title "evaluations" y 720 320) "</div>"))
    (define (row e)
      (format #f "<tr data-cell=\"~a\"~a><td>~a</td><td>~a</td><td>~a</td>~a<td>~a</td><td>~a</td></tr>"
              (html (elite-cell e)) (if (assv (elite-cell e) glb) " class=\"playable\"" "")
              (html (elite-cell e)) (html (format #f "~,4f" (elite-fitness e)))
              (html (let ((d (elite-distance e))) (if d (format #f "~,2f" d) "-")))
              (string-concatenate (map (lambda (v) (format #f "<td>~a</td>" (html (format #f "~,3f" v)))) (vector->list (elite-features e))))
              (html (or (assq-ref (elite-stats e) 'exit) "-")) (html (elite-evaluation e))))
    (let ((page
           (string-append
            "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
            "<title>evomotion archive: " (html label) "</title><style>" (read-text (data-file "report.css"))
            " .heatmap [data-cell], tr.playable { cursor: pointer; } tr.current td { background: #ffe9a8; }</style></head>\n<body>\n"
            "<h1>" (html label) ": MAP-Elites archive</h1>"
            "<p class=\"lead\">"
            (html (format #f "~a of ~a cells filled after ~a evaluations; QD-score ~,3f; best fitness ~a"
                          (archive-filled a) (archive-size a) (archive-evaluations a) (archive-qd-score a)
                          (if best (format #f "~,4f (cell ~a~a)" (elite-fitness best) (elite-cell best)
                                           (let ((d (elite-distance best))) (if d (format #f ", ~,2f m" d) "")))
                              "-")))
            "</p>\n"
            "<div class=\"cols\"><div>" (archive-heatmap-svg a)
            "<p class=\"note\">Click a cell (or a row below) to play its controller.</p></div><div>"
            (if (and sim? scripts)
                (string-append
                 "<p id=\"playing\" class=\"lead\"></p>" (motion-view-html))
                "<p class=\"note\">No 3D view (an expression task, or three.js was not found).</p>")
            "</div></div>\n<h2>Run</h2><div class=\"cols\">"
            (table `(("task" . ,(html label))
                     ("descriptors" . ,(html (string-join (map (lambda (d) (format #f "~a [~a, ~a]" (descriptor-spec d) (car (descriptor-range d)) (cdr (descriptor-range d))))
                                                               (archive-descriptors a)) "; ")))
                     ("archive" . ,(html (format #f "~a ~a" (archive-kind a) (archive-shape a))))
                     ("status" . ,(html (or (archive-status a) "-")))
                     ("evaluations" . ,(html (archive-evaluations a)))
                     ("coverage" . ,(html (format #f "~,2f%" (* 100 (archive-coverage a)))))
                     ("QD-score" . ,(html (format #f "~,3f (offset ~a)" (archive-qd-score a) (archive-qd-offset a))))
                     ("wall time" . ,(html (let ((s (archive-run-ref a 'seconds))) (if s (format #f "~,1f s" s) "not recorded"))))
                     ("threads" . ,(html (or threads "not recorded")))
                     ("evomotion" . ,(html %evomotion-version))))
            (string-append "<div><h3>settings</h3>" (table (settings-rows settings)) "</div>")
            (if (null? (task-settings task)) ""
                (string-append "<div><h3>task settings</h3>" (table (settings-rows (task-settings task))) "</div>"))
            "</div>\n"
            (if (pair? history)
                (string-append "<h2>Curves</h2><div class=\"plots\">"
                               (plot `(("coverage (share of cells)" . ,(map (lambda (e) (assq-ref e 'coverage)) history))) "coverage" "share of cells")
                               (plot `(("QD-score" . ,(map (lambda (e) (assq-ref e 'qd-score)) history))) "QD-score" "sum of fitness - offset")
                               (plot `(("best" . ,(map (lambda (e) (let ((b (assq-ref e 'best))) (if (and (real? b) (finite? b)) b +nan.0))) history))) "best fitness" "fitness")
                               "</div>")
                "")
            "\n<h2>Elites</h2><p class=\"lead\">Fittest first"
            (if (< (length played) (length ranked)) (format #f "; the ~a fittest can be played" (length played)) "")
            ".</p><table class=\"elites\"><tr><th>cell</th><th>fitness</th><th>+Z (m)</th>"
            (string-concatenate (map (lambda (d) (format #f "<th>~a</th>" (html (descriptor-name d)))) (archive-descriptors a)))
            "<th>exit</th><th>evaluation</th></tr>"
            (string-concatenate (map row ranked))
            "</table>\n<footer>Written by evomotion " (html %evomotion-version) ". Each motion is its elite replayed and exported as glTF at "
            (number->string fps) " frames a second, inlined with three.js r111.</footer>\n"
            (if (and scripts (pair? glb))
                (string-append
                 (string-concatenate (map (lambda (s) (string-append "<script>" s "\n</script>\n")) scripts))
                 (string-concatenate (map (lambda (c) (format #f "<script id=\"cell-~a\" type=\"application/octet-stream\">~a</script>\n" (car c) (cdr c))) glb))
                 "<script id=\"motion-data\" type=\"application/octet-stream\">" (cdar glb) "</script>\n"
                 "<script>" (read-text (data-file "report.js")) "</script>\n"
                 "<script>" (read-text (data-file "archive.js")) "</script>\n")
                "")
            "</body></html>\n")))
      (%write-file-atomic file page)
      file)))
