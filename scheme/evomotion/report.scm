;;; (evomotion report): animation out: glTF 2.0 export and the self-contained HTML run report.
;;;
;;;   (export-gltf controller walk-task "walker.glb")             ; or "walker.gltf"; #:fps 30
;;;   (report-run "out/walk")                                     ; writes out/walk/report.html
;;;   evomotion --report out/walk                                 ; the same from the shell
;;;
;;; evolve's #:out DIR writes best.glb, run.scm (wall time, threads, task and settings) and
;;; report.html next to best.gp, best.bvh and stats.tsv (write-result). The report is one HTML
;;; file that works offline: the task and settings, wall time and thread count, fitness,
;;; style-point, size and diversity curves (SVG), the best controller's simplified program per
;;; DOF, its distance, and a 3D view of the best motion: three.js r111 with its GLTFLoader and
;;; OrbitControls (Debian's libjs-three) and the best run's GLB, all inlined. docs/scheme.md.
(define-module (evomotion report)
  #:use-module (evomotion primitives)
  #:use-module (evomotion config)
  #:use-module (evomotion errors)
  #:use-module (evomotion genomes)
  #:use-module (evomotion controllers)
  #:use-module (evomotion runs)
  #:use-module (evomotion tasks)
  #:use-module (evomotion checkpoints)
  #:use-module ((evomotion provenance) #:select (task-with-figure controller-figure-text))
  #:use-module (evomotion markup)
  #:use-module (srfi srfi-1)
  #:use-module (ice-9 textual-ports)
  #:use-module (ice-9 format)
  #:export (export-gltf
            write-run-info
            read-run-info
            read-stats
            write-run-report
            report-run))

;;; glTF

(define*/checked (export-gltf controller task file #:key (fps 30))
  "Replay CONTROLLER on TASK and write the motion to FILE as glTF 2.0: binary if FILE ends in
.glb, JSON with the buffer embedded if it ends in .gltf. One joint node per body at the body's
pivot (BVH figures: named and placed as the BVH's joints; they form a skin), a box mesh node
per body (named as the body), one animation keyed #:fps times a second (1 to 1000), metres, Y
up (docs/gltf.md). Returns the run record. CONTROLLER 'clip writes TASK's reference clip
instead (a track-task's: the clip played as it is, no simulation, for #:max-steps steps;
docs/deepmimic.md, \"Exports\"), to lay beside a tracker's motion."
  (unless (and (task? task) (task-def task))
    (raise-usage-error "export-gltf" "needs a simulation task, not ~s" task))
  (unless (string? file)
    (raise-usage-error "export-gltf" "the file must be a string ending in .glb or .gltf, not ~s" file))
  (unless (and (real? fps) (not (nan? fps)) (<= 1 fps 1000))
    (raise-usage-error "export-gltf" "#:fps must be a real in [1, 1000], not ~s" fps))
  (if (eq? controller 'clip)
      (%export-clip-gltf (task-def task) file (exact->inexact fps))
      (%export-gltf controller (task-def task) file (exact->inexact fps))))

;;; Files of a finished run

(define (parse-fail subr file line column fmt . args)
  "Raise an evomotion-parse-error at FILE:LINE:COLUMN (1-based)."
  (let ((what (apply format #f fmt args)))
    (throw 'evomotion-parse-error subr "~A" (list (format #f "~a:~a:~a: ~a" file line column what))
           (list file line column what))))

(define (read-guarded subr file)
  "The text of FILE as every evomotion reader reads it (%read-file: a regular file within the
size limit; a FIFO or device is refused at once, naming FILE), errors naming SUBR."
  (require-argument subr (string? file) "the file must be a file name (a string)" file)
  (catch 'evomotion-error
    (lambda () (%read-file file))
    (lambda (key who fmt args data) (throw key subr fmt args data))))

(define run-info-version 1)

(define (write-run-info file entries)
  "Write the run file FILE (run.scm): (evomotion-run 1), then one (KEY VALUE) form per entry
of the alist ENTRIES, atomically."
  (require-argument "write-run-info" (and (string? file) (not (string-null? file))) "the first argument must be a file name" file)
  (require-argument "write-run-info" (and (list? entries) (every pair? entries)) "the entries must be an alist" entries)
  (%write-file-atomic
   file
   (call-with-output-string
     (lambda (port)
       (format port ";; evomotion run: written by evolve's #:out, read by report-run~%")
       (write `(evomotion-run ,run-info-version) port)
       (newline port)
       (for-each (lambda (e) (write (list (car e) (cdr e)) port) (newline port)) entries)))))

(define (read-run-info file)
  "The entries of run file FILE as an alist. Raises an evomotion-parse-error at the offending
form for anything but (evomotion-run 1) followed by (KEY VALUE) forms."
  (call-with-input-string (read-guarded "read-run-info" file)
    (lambda (port)
      (let loop ((acc '()) (first? #t))
        (let* ((line (+ 1 (port-line port))) (column (+ 1 (port-column port)))
               (form (catch #t (lambda () (read port))
                       (lambda (key . args) (parse-fail "report-run" file line column "unreadable text (~a)" key)))))
          (cond ((eof-object? form)
                 (when first? (parse-fail "report-run" file 1 1 "empty; expected (evomotion-run 1)"))
                 (reverse acc))
                (first?
                 (unless (equal? form `(evomotion-run ,run-info-version))
                   (parse-fail "report-run" file (+ 1 (port-line port)) 1 "expected (evomotion-run ~a), not ~s"
                               run-info-version form))
                 (loop acc #f))
                ((and (list? form) (= (length form) 2) (symbol? (car form)))
                 (loop (cons (cons (car form) (cadr form)) acc) #f))
                (else (parse-fail "report-run" file (+ 1 (port-line port)) 1 "expected (KEY VALUE), not ~s" form))))))))

(define (read-stats file)
  "The history that stats.tsv FILE (write-stats) records, oldest first: one alist per row with
the columns as keys (generation best mean median mean-size distinct invalid phase best-size
best-introns limit oversized, then distance body-lengths steps for simulation tasks), the style-point
columns after them collected under 'terms, an island run's island-best and island-mean (lists,
one value per island), a live run's edits column under 'edits, and the tune column of evolve #:tune-every under 'tune. Raises
an evomotion-parse-error naming the line and column of a bad header or value."
  (let* ((text (read-guarded "read-stats" file))
         (lines (filter (lambda (l) (not (string-null? l))) (string-split text #\newline))))
    (when (null? lines) (parse-fail "read-stats" file 1 1 "empty; expected a header line"))
    (let* ((header (map string->symbol (string-split (car lines) #\tab)))
           (known '(generation best mean median mean-size distinct invalid phase best-size best-introns limit
                    oversized distance body-lengths steps island-best island-mean edits tune))
           (terms (filter (lambda (c) (not (memq c known))) header)))
      (unless (and (pair? header) (eq? (car header) 'generation))
        (parse-fail "read-stats" file 1 1 "expected a header starting with generation"))
      (let loop ((rows (cdr lines)) (n 2) (acc '()))
        (if (null? rows)
            (reverse acc)
            (let ((fields (string-split (car rows) #\tab)))
              (unless (= (length fields) (length header))
                (parse-fail "read-stats" file n 1 "~a fields, but the header names ~a" (length fields) (length header)))
              (let* ((columns
                      (let fields-loop ((fs fields) (col 1) (out '()))
                        (if (null? fs)
                            (reverse out)
                            (let ((v (catch #t (lambda () (with-input-from-string (car fs) read))
                                       (lambda _ (parse-fail "read-stats" file n col "unreadable value ~s" (car fs))))))
                              (unless (or (number? v) (symbol? v)
                                          (and (list? v) (memq (list-ref header (- (length header) (length fs))) '(island-best island-mean edits tune))))
                                (parse-fail "read-stats" file n col "expected a number, not ~s" (car fs)))
                              (fields-loop (cdr fs) (+ col 1 (string-length (car fs))) (cons v out))))))
                     (row (map cons header columns)))
                (loop (cdr rows) (+ n 1)
                      (cons (append (filter (lambda (e) (memq (car e) known)) row)
                                    (list (cons 'terms (filter (lambda (e) (memq (car e) terms)) row))))
                            acc)))))))))

;;; HTML

(define html
  ;; TEXT (any object, displayed) escaped for HTML ((evomotion markup)).
  markup)

(define (number-text v)
  "A short text for a setting or statistic value."
  (cond ((and (real? v) (inexact? v) (or (nan? v) (inf? v))) (if (nan? v) "nan" (if (> v 0) "+inf" "-inf")))
        ((and (real? v) (inexact? v)) (let* ((s (format #f "~,4f" v))
                                             (s (string-trim-right (string-trim-right s #\0) #\.)))
                                        ;; -0.0, or a negative that rounds to it: no "-0".
                                        (if (string=? s "-0") "0" s)))
        ((string? v) v)
        (else (call-with-output-string (lambda (p) (write v p))))))

(define (table rows)
  "An HTML table of ((LABEL . VALUE-HTML) ...)."
  (string-append "<table>"
                 (string-concatenate
                  (map (lambda (r) (format #f "<tr><th>~a</th><td>~a</td></tr>" (html (car r)) (cdr r))) rows))
                 "</table>"))

(define (island-html entry)
  "The island model's table of the history ENTRY (the last generation's): each island's best and
mean fitness (evolve #:islands); \"\" for a single population."
  (let ((bests (and (pair? entry) (assq-ref entry 'island-best)))
        (means (and (pair? entry) (assq-ref entry 'island-mean))))
    (if (not (and (list? bests) (list? means) (= (length bests) (length means))))
        ""
        (string-append
         (format #f "<div id=\"islands\"><h3>islands (generation ~a)</h3>" (html (assq-ref entry 'generation)))
         (table (map (lambda (j b m)
                       (cons (format #f "island ~a" j)
                             (html (format #f "best ~a, mean ~a" (number-text b) (number-text m)))))
                     (iota (length bests)) bests means))
         "</div>"))))

(define (settings-rows alist)
  "Table rows for a settings alist, values as text."
  (map (lambda (e) (cons (symbol->string (car e)) (html (number-text (cdr e))))) alist))

(define (read-text file)
  "The contents of FILE as UTF-8 text."
  (call-with-input-file file get-string-all #:encoding "UTF-8"))

(define (data-file name)
  "The path of NAME (report.js, report.css) beside this module on the load path."
  (or (search-path %load-path (string-append "evomotion/" name))
      (raise-usage-error "write-run-report" "~a is not on the load path (next to report.scm)" name)))

(define three-files
  ;; three.js r111 in Debian's libjs-three layout, in the order the report inlines them.
  '("build/three.min.js" "examples/js/loaders/GLTFLoader.js" "examples/js/controls/OrbitControls.js"))

(define (three-scripts)
  "The three.js scripts to inline, or #f with a warning if they are missing."
  (let* ((dir (%three-js-dir))
         (paths (map (lambda (f) (string-append dir "/" f)) three-files))
         (missing (filter (lambda (p) (not (file-exists? p))) paths)))
    (if (null? missing)
        (map read-text paths)
        (begin
          (format (current-error-port)
                  "warning: the run report has no 3D view: ~a is missing (install Debian's libjs-three or set EVOMOTION_THREE_DIR)~%"
                  (car missing))
          #f))))

(define (svg-plot xs series title y-label)
  "An inline SVG line plot of SERIES ((LABEL . YS) ...) over XS, scalable (a viewBox added)."
  (let* ((w 720) (h 320)
         (svg (%series-svg xs series title "generation" y-label w h))
         (tag (format #f "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"~a\" height=\"~a\"" w h)))
    (string-append "<div class=\"plot\">"
                   (if (string-prefix? tag (string-trim svg))
                       (string-append (format #f "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 ~a ~a\" width=\"~a\" height=\"~a\""
                                              w h w h)
                                      (substring (string-trim svg) (string-length tag)))
                       (let ((start (string-contains svg "<svg"))) (if start (substring svg start) svg)))
                   "</div>")))

(define (motion-view-html)
  "The 3D view's canvas and controls, which report.js drives."
  (string-append
   "<div id=\"view\"><canvas id=\"canvas\"></canvas></div>"
   "<div id=\"controls\"><button id=\"play\" disabled>Pause</button>"
   "<input id=\"scrub\" type=\"range\" min=\"0\" max=\"1\" step=\"0.01\" value=\"0\" disabled aria-label=\"time\">"
   "<span id=\"clock\">0.00 s</span>"
   "<label>speed <select id=\"speed\"><option value=\"0.25\">0.25x</option><option value=\"0.5\">0.5x</option>"
   "<option value=\"1\" selected>1x</option><option value=\"2\">2x</option></select></label></div>"
   "<p class=\"note\" id=\"floor-note\">The floor's squares are 1 m; the red ring marks where the root started.</p>"))

(define (column history key)
  "The values of KEY over HISTORY, as reals (+nan.0 where absent or not finite)."
  (map (lambda (e) (let ((v (assq-ref e key))) (if (and (real? v) (not (inf? v))) (exact->inexact v) +nan.0)))
       history))

(define (duration-text seconds)
  "SECONDS as \"1 h 02 min 03 s\", \"2 min 03.4 s\" or \"12.3 s\"."
  (let* ((s (exact->inexact seconds)) (h (inexact->exact (floor (/ s 3600))))
         (m (inexact->exact (floor (/ (- s (* h 3600)) 60)))) (r (- s (* h 3600) (* m 60))))
    (cond ((> h 0) (format #f "~a h ~2,'0d min ~2,'0d s" h m (inexact->exact (round r))))
          ((> m 0) (format #f "~a min ~4,1f s" m r))
          (else (format #f "~,1f s" r)))))

(define max-report-frames
  ;; The most frames of motion a run report embeds (5 minutes at 30 fps, about 2 MB of glTF for
  ;; the Sims figure): a longer run is sampled more sparsely (report-fps), and says so.
  9000)

(define (task-duration task)
  "The longest run of simulation TASK in seconds (max-steps times the step), or #f."
  (let ((steps (assq-ref (task-settings task) 'max-steps)) (dt (assq-ref (task-settings task) 'step)))
    (and (real? steps) (real? dt) (exact->inexact (* steps dt)))))

(define (report-fps task fps)
  "The frame rate a report samples TASK's motion at: FPS, or lower (down to one frame in 1000 s)
when a run of the task's full length would need more than max-report-frames frames."
  (let ((duration (task-duration task)))
    (if (and duration (> (* duration fps) max-report-frames))
        (max 0.001 (/ max-report-frames duration))
        fps)))

(define*/checked (write-run-report file #:key task (settings '()) (history '()) best (seconds #f) (threads #f)
                           (status #f) (fps 30))
  "Write the run report FILE (HTML, one self-contained file): TASK (a task) evolved with the
evolve SETTINGS alist, its HISTORY (one alist per generation, as in result-history or
read-stats), its BEST controller, the wall time SECONDS and THREADS (#f: not recorded) and the
STATUS text (complete, interrupted, ...). For a simulation task the best controller is
replayed once for its distance and its motion (glTF at #:fps, inlined with three.js; sampled
more sparsely, and saying so, when the task's longest run would exceed max-report-frames, 9000
frames: a report of a run of 2e6 steps stays a few MB). With no
HISTORY (the default) it is a replay report of BEST alone: no curves, no run statistics."
  (unless (task? task) (raise-usage-error "write-run-report" "#:task must be a task, not ~s" task))
  (unless (and (list? history) (every pair? history))
    (raise-usage-error "write-run-report" "#:history must be a list of generation entries (alists)"))
  (unless (controller? best) (raise-usage-error "write-run-report" "#:best must be a controller, not ~s" best))
  (let* ((sim? (task-def task))
         (sampled (and sim? (report-fps task fps)))
         (motion (and sim? (%gltf-base64 best (task-def task) (exact->inexact sampled))))
         (run (and motion (cdr motion)))
         (scripts (and sim? (three-scripts)))
         (last-entry (if (pair? history) (last history) '()))
         (gens (map (lambda (e) (exact->inexact (assq-ref e 'generation))) history))
         (term-names (map car (or (assq-ref last-entry 'terms) '())))
         (task-label (if (task-name task) (symbol->string (task-name task)) "(unnamed task)"))
         (meta (controller-meta best))
         (fitness (or (assq-ref meta 'fitness) (assq-ref last-entry 'best) "-")))
    (define (distance-rows)
      (if (not run)
          '()
          (let* ((a (run-start-position run)) (b (run-final-position run))
                 (dx (- (vector-ref b 0) (vector-ref a 0))) (dz (- (vector-ref b 2) (vector-ref a 2)))
                 (d (sqrt (+ (* dx dx) (* dz dz))))
                 ;; The body length of stats.tsv and the progress line: the standing height.
                 (len (run-body-height run)))
            `(("distance along +z" . ,(format #f "~,3f m = ~,2f body lengths (~,3f m: the figure's standing height, as in stats.tsv)"
                                               dz (if (zero? len) 0.0 (/ dz len)) len))
              ("horizontal distance" . ,(format #f "~,3f m from start to end, in any direction" d))
              ("run" . ,(html (format #f "~a steps, ended: ~a~a" (run-steps run) (run-exit-reason run)
                                      (if (run-failed? run) " (failed)" ""))))))))
    (define (program)
      (string-concatenate
       (map (lambda (dof)
              (let* ((g (controller-genome best dof)) (s (genome-simplify g)))
                (format #f "<div class=\"dof\">~a <span class=\"note\">(~a node~a, simplified from ~a)</span></div><pre>~a</pre>"
                        (html dof) (genome-size s) (if (= 1 (genome-size s)) "" "s") (genome-size g)
                        (html (genome->string s)))))
            (controller-dofs best))))
    (define (plots)
      (string-append
       "<div class=\"plots\">"
       (svg-plot gens `(("best" . ,(column history 'best)) ("mean" . ,(column history 'mean))
                        ("median" . ,(column history 'median)))
                 "fitness" "fitness")
       (if (null? term-names)
           ""
           (svg-plot gens (map (lambda (t)
                                 (cons (symbol->string t)
                                       (map (lambda (e) (let ((v (assq-ref (or (assq-ref e 'terms) '()) t)))
                                                          (if (real? v) (exact->inexact v) +nan.0)))
                                            history)))
                               (take term-names (min 8 (length term-names))))
                     "style points of each generation's best (raw penalties)" "penalty"))
       (svg-plot gens `(("mean size" . ,(column history 'mean-size)) ("best's size" . ,(column history 'best-size)))
                 "genome size" "nodes per controller")
       (svg-plot gens `(("distinct controllers" . ,(column history 'distinct)))
                 "diversity" "controllers")
       "</div>"))
    (let ((page
           (string-append
            "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
            "<title>evomotion: " (html task-label) "</title><style>" (read-text (data-file "report.css")) "</style></head>\n<body>\n"
            "<h1>" (html task-label) "</h1>"
            (if (pair? history)
                (format #f "<p class=\"lead\">~a generations of ~a, ~a; best fitness ~a</p>\n"
                        (length history) (html (or (assq-ref settings 'pop) "?")) (html (or status "finished"))
                        (html (number-text fitness)))
                (format #f "<p class=\"lead\">A replay of one controller (fitness ~a); no evolution history</p>\n"
                        (html (number-text fitness))))
            (if sim?
                (string-append
                 "<h2>Best motion</h2>"
                 (if scripts
                     (motion-view-html)
                     "<p class=\"note\">No 3D view: three.js (Debian's libjs-three) was not found when this report was written.</p>")
                 (if (< sampled fps)
                     (format #f "<p class=\"note\" id=\"motion-sampled\">The motion is sampled at ~a frames per second, not ~a, so that the report embeds at most ~a frames of this task's ~a s (~a steps of ~a s).</p>"
                             (html (number-text (exact->inexact sampled))) (html (number-text fps)) max-report-frames
                             (html (number-text (task-duration task)))
                             (html (assq-ref (task-settings task) 'max-steps)) (html (assq-ref (task-settings task) 'step)))
                     "")
                 (table (distance-rows)))
                "")
            "\n<h2>Run</h2><div class=\"cols\">"
            (table `(("task" . ,(html task-label))
                     ("creature" . ,(html (or (task-creature-name task) "-")))
                     ("degrees of freedom" . ,(html (string-join (map symbol->string (task-dofs task)) " ")))
                     ("status" . ,(html (or status "finished")))
                     ("generations" . ,(html (length history)))
                     ("wall time" . ,(html (if seconds (duration-text seconds) "not recorded")))
                     ("threads" . ,(html (or threads "not recorded")))
                     ("best fitness" . ,(html (number-text fitness)))
                     ("best found in generation" . ,(html (or (assq-ref meta 'generation) (assq-ref last-entry 'generation) "-")))
                     ("evomotion" . ,(html %evomotion-version))))
            (if (null? settings) "" (string-append "<div><h3>evolve settings</h3>" (table (settings-rows settings)) "</div>"))
            (island-html last-entry)
            (if (null? (task-settings task)) ""
                (string-append "<div><h3>task settings</h3>" (table (settings-rows (task-settings task))) "</div>"))
            "</div>\n" (if (pair? history) (string-append "<h2>Curves</h2>" (plots)) "")
            "\n<h2>Best controller</h2><p class=\"lead\">Each DOF's genome after genome-simplify (the same function; best.gp holds the genomes as evolved).</p>"
            (program)
            "\n<footer>Written by evomotion " (html %evomotion-version) ". The motion is the controller replayed and exported as glTF (for an evolve run: the bytes of best.glb), inlined with three.js r111.</footer>\n"
            (if scripts
                (string-append
                 (string-concatenate (map (lambda (s) (string-append "<script>" s "\n</script>\n")) scripts))
                 "<script id=\"motion-data\" type=\"application/octet-stream\">" (car motion) "</script>\n"
                 "<script>" (read-text (data-file "report.js")) "</script>\n")
                "")
            "</body></html>\n")))
      (%write-file-atomic file page)
      file)))

;;; --report DIR

(define (newest-checkpoint-header dir)
  "The header of the newest complete checkpoint in DIR/checkpoints or DIR (its checksum and
(end N) checked, as resume checks them), or '(): a damaged or truncated newest one is passed
over, with a line saying so, for the one before."
  (let* ((in (lambda (d) (if (and (file-exists? d) (file-is-directory? d)) (checkpoint-files d) '())))
         (files (let ((a (in (string-append dir "/checkpoints")))) (if (pair? a) a (in dir)))))
    (let loop ((files files))
      (if (null? files)
          '()
          (let ((forms (catch #t
                         (lambda () (read-checkpoint-forms (car files) (lambda (text) text) "report-run"))
                         (lambda (key . args)
                           (format #t "report-run: cannot use ~a: ~a~%" (car files) (condition-text (cons key args)))
                           #f))))
            (if forms (car forms) (loop (cdr files))))))))

(define (run-info-position file key)
  "(LINE . COLUMN), 1-based, of the form (KEY ...) in the run file FILE, or (1 . 1)."
  (define (skip-blank port)
    ;; Whitespace and ; comments, so the position taken is the form's own "(".
    (let ((c (peek-char port)))
      (cond ((eof-object? c) #t)
            ((char-whitespace? c) (read-char port) (skip-blank port))
            ((char=? c #\;) (let line () (let ((d (read-char port))) (unless (or (eof-object? d) (char=? d #\newline)) (line))))
                             (skip-blank port))
            (else #t))))
  (or (false-if-exception
       (call-with-input-string (read-guarded "read-run-info" file)
         (lambda (port)
           (let loop ()
             (skip-blank port)
             (let* ((line (+ 1 (port-line port))) (column (+ 1 (port-column port))) (form (read port)))
               (cond ((eof-object? form) #f)
                     ((and (pair? form) (eq? (car form) key)) (cons line column))
                     (else (loop))))))))
      '(1 . 1)))

(define (check-run-info file info)
  "Raise an evomotion-parse-error at the form in FILE (run.scm) unless its recorded seconds and
threads are what write-result writes: #f, or a finite real >= 0 and a positive integer."
  (define (fail key fmt value)
    (let ((at (run-info-position file key)))
      (parse-fail "report-run" file (car at) (cdr at) fmt value)))
  (let ((seconds (assq-ref info 'seconds)) (threads (assq-ref info 'threads)))
    (unless (or (not seconds) (and (real? seconds) (not (nan? seconds)) (not (inf? seconds)) (>= seconds 0)))
      (fail 'seconds "(seconds ~s): expected #f or a finite number of seconds >= 0" seconds))
    (unless (or (not threads) (and (exact-integer? threads) (> threads 0)))
      (fail 'threads "(threads ~s): expected #f or a positive integer" threads))))

(define*/checked (report-run dir #:key (task #f) (file #f))
  "Write DIR/report.html (or #:file) for the finished run whose #:out directory is DIR: from
its stats.tsv and best.gp, its run.scm (wall time, threads, task, settings) and, where run.scm
is absent, its newest checkpoint (in DIR/checkpoints or DIR). The task is the one registered
under the recorded name with the recorded task settings; #:task gives it instead (needed for
a task no one registered). Returns the file written."
  (unless (string? dir) (raise-usage-error "report-run" "the directory must be a string, not ~s" dir))
  (for-each (lambda (f)
              (unless (file-exists? (string-append dir "/" f))
                (raise-usage-error "report-run" "~a/~a is missing: not the #:out directory of a finished run" dir f)))
            '("stats.tsv" "best.gp"))
  (let* ((info (let ((f (string-append dir "/run.scm")))
                 (if (file-exists? f) (let ((i (read-run-info f))) (check-run-info f i) i) '())))
         (cp (if (every (lambda (k) (assq k info)) '(task task-settings settings)) '() (newest-checkpoint-header dir)))
         (lookup (lambda (key) (cond ((assq key info) => cdr) ((assq key cp) => cdr) (else #f))))
         (best (read-controller (string-append dir "/best.gp")))
         (name (or (lookup 'task) (assq-ref (controller-meta best) 'task)))
         (base (or task
                   (and name (find-task name) (task-with-figure (find-task name) (controller-figure-text best)))
                   (if name
                       (raise-usage-error "report-run" "the run's task ~a is not registered; register-task! it (load the script that defines it) or pass #:task"
                                          name)
                       (raise-usage-error "report-run" "the run records no task name (its task was unnamed); pass #:task"))))
         (t (if (and (not task) (task-def base) (lookup 'task-settings))
                (task-with base #:settings (lookup 'task-settings))
                base))
         (history (read-stats (string-append dir "/stats.tsv"))))
    (write-run-report (or file (string-append dir "/report.html"))
                      #:task t #:settings (or (lookup 'settings) '()) #:history history #:best best
                      #:seconds (assq-ref info 'seconds) #:threads (assq-ref info 'threads)
                      #:status (or (assq-ref info 'status) (and (pair? cp) "checkpointed")))))
