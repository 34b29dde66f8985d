;;; Animation out: export-gltf, the files #:out writes (best.glb, run.scm, report.html),
;;; report-run and evomotion --report, and their errors. Leaves report-run/ in the working
;;; directory (build/tests/scheme): the run whose report.html the browser test opens.
(use-modules (srfi srfi-64) (srfi srfi-1) (ice-9 textual-ports) (ice-9 threads) (evomotion) (evomotion primitives) (harness))

(test-begin "report")

(define source-dir (dirname (dirname (or (getenv "EVO_TEST_DATA") "tests/data"))))
(define walker (read-controller (string-append source-dir "/examples/gallery/walker.gp")))
(define task (task-with (controller-task walker) #:max-steps 450))   ; on the friction it was evolved under

(define (key-of thunk) (let ((c (condition-of thunk))) (and c (car c))))
(define (message-of thunk)
  (let ((c (condition-of thunk)))
    (and c (call-with-output-string (lambda (p) (print-exception p #f (car c) (cdr c)))))))
(define (escape text)
  "TEXT with < and > as HTML entities."
  (string-concatenate (map (lambda (c) (case c ((#\<) "&lt;") ((#\>) "&gt;") (else (string c)))) (string->list text))))
(define (slurp file) (call-with-input-file file get-string-all #:encoding "UTF-8"))
(define (quietly thunk) (let ((v #f)) (with-output-to-string (lambda () (set! v (thunk)))) v))

(test-group "export-gltf"
  (let* ((glb (temp-file "w.glb")) (gltf (temp-file "w.gltf"))
         (r (export-gltf walker task glb)))
    (test-assert "returns the replay's run record" (run=? r (simulate walker task)))
    (test-equal "a .glb file starts with the GLB magic" "glTF" (substring (slurp glb) 0 4))
    (export-gltf walker task gltf #:fps 24)
    (test-assert ".gltf is JSON with its buffer embedded"
      (and (string-prefix? "{" (slurp gltf)) (string-contains (slurp gltf) "data:application/octet-stream;base64,")))
    (test-equal "another #:fps keys another count of frames: 24 fps over 4.05 s"
      98 (let ((m (string-contains (slurp gltf) "\"frames\": "))) (string->number (substring (slurp gltf) (+ m 10) (+ m 12))))))
  (test-equal "a file name without .glb or .gltf" 'evomotion-usage-error
    (key-of (lambda () (export-gltf walker task (temp-file "w.obj")))))
  (test-assert "the message names export-gltf and the extensions"
    (let ((m (message-of (lambda () (export-gltf walker task (temp-file "w.obj"))))))
      (and (string-contains m "export-gltf") (string-contains m ".glb"))))
  (test-assert "nothing is written for a bad name" (not (file-exists? (temp-file "w.obj"))))
  (for-each (lambda (fps)
              (test-equal (format #f "#:fps ~s" fps) 'evomotion-usage-error
                (key-of (lambda () (export-gltf walker task (temp-file "f.glb") #:fps fps)))))
            '(0 0.5 1001 +nan.0 "30"))
  (test-equal "an expression task has no motion" 'evomotion-usage-error
    (key-of (lambda () (export-gltf walker (make-expression-task #:name 'x #:fitness (lambda (c p) 0))
                                    (temp-file "e.glb"))))))

;; A short run seeded with the gallery walker (the elite keeps it): its #:out directory.
(define out (string-append (getcwd) "/report-run"))
(define result
  (quietly (lambda () (evolve task #:pop 6 #:generations 2 #:seed 5 #:threads 1 #:seeds (list walker)
                              #:checkpoint (string-append out "/checkpoints") #:overwrite #t #:out out))))

(test-group "#:out"
  (for-each (lambda (f) (test-assert (string-append "writes " f) (file-exists? (string-append out "/" f))))
            '("best.gp" "best.bvh" "best.glb" "stats.tsv" "run.scm" "report.html"))
  (test-equal "best.glb is export-gltf's file for the best"
    (slurp (string-append out "/best.glb"))
    (let ((again (temp-file "again.glb"))) (export-gltf (result-best result) task again) (slurp again)))
  (let ((info (read-run-info (string-append out "/run.scm"))))
    (test-equal "run.scm: threads" 1 (assq-ref info 'threads))
    (test-assert "run.scm: the wall time" (and (real? (assq-ref info 'seconds)) (> (assq-ref info 'seconds) 0)))
    (test-equal "run.scm: the task" 'walk-task (assq-ref info 'task))
    (test-equal "run.scm: the task settings" (task-settings task) (assq-ref info 'task-settings))
    (test-equal "run.scm: the evolve settings" (result-settings result) (assq-ref info 'settings))
    (test-equal "run.scm: the status" "complete" (assq-ref info 'status)))
  (test-equal "read-stats reads stats.tsv back as the history"
    (map (lambda (e) (map (lambda (k) (assq-ref e k)) '(generation best mean median mean-size distinct terms)))
         (result-history result))
    (map (lambda (e) (map (lambda (k) (assq-ref e k)) '(generation best mean median mean-size distinct terms)))
         (read-stats (string-append out "/stats.tsv")))))

(define report (slurp (string-append out "/report.html")))

(test-group "report.html"
  (test-assert "one HTML document" (and (string-prefix? "<!DOCTYPE html>" report) (string-suffix? "</html>\n" report)))
  (test-assert "the task" (string-contains report "<h1>walk-task</h1>"))
  (for-each (lambda (dof)
              (let ((text (genome->string (genome-simplify (controller-genome (result-best result) dof)))))
                (test-assert (format #f "the simplified genome of ~a" dof)
                  (string-contains report
                                   (string-append "<pre>" (escape text) "</pre>")))))
            (controller-dofs (result-best result)))
  (let* ((r (simulate (result-best result) task))
         (z (- (vector-ref (run-final-position r) 2) (vector-ref (run-start-position r) 2))))
    (test-assert "the distance in metres and body lengths (2 m)"
      (string-contains report (format #f "~,3f m = ~,2f body lengths" z (/ z 2)))))
  ;; A humanoid's body length is its standing height, as stats.tsv and the progress line have
  ;; it (not its root box).
  (let* ((h (task-with humanoid-walk-task #:max-steps 40))
         (dir (temp-file "humanoid-report"))
         (res (quietly (lambda () (evolve h #:pop 2 #:generations 1 #:seed 1 #:threads 1 #:progress #f #:out dir))))
         (text (slurp (string-append dir "/report.html")))
         (height (run-body-height (result-best-run res)))
         (entry (car (read-stats (string-append dir "/stats.tsv")))))
    (test-assert "the DeepMimic humanoid's standing height is over 1 m" (> height 1.0))
    (test-assert "the report divides by the standing height, as stats.tsv does"
      (string-contains text (format #f "(~,3f m: the figure's standing height" height)))
    (test-equal "stats.tsv's body-lengths is that distance over the same height"
                (/ (assq-ref entry 'distance) height) (assq-ref entry 'body-lengths)))
  (for-each (lambda (dof)
              (let* ((g (controller-genome (result-best result) dof)) (n (genome-size (genome-simplify g))))
                (test-assert (format #f "~a: its size, ~a node~a" dof n (if (= n 1) "" "s"))
                  (string-contains report (format #f "(~a node~a, simplified from ~a)" n (if (= n 1) "" "s")
                                                  (genome-size g))))))
            (controller-dofs (result-best result)))
  (test-equal "no negative zero in the report's numbers" '("0" "0" "-0.0012" "2.5")
              (map (@@ (evomotion report) number-text) '(-0.0 -0.00001 -0.00123 2.5)))
  (test-assert "wall time and threads" (and (string-contains report "wall time") (string-contains report "<th>threads</th><td>1</td>")))
  (test-assert "the fitness, style-point, size and diversity plots"
    (every (lambda (s) (string-contains report s)) '(">fitness<" "style points" "genome size" "diversity")))
  (test-equal "the motion inlined is best.glb" (%base64-file (string-append out "/best.glb"))
    (let* ((tag "<script id=\"motion-data\" type=\"application/octet-stream\">")
           (start (+ (string-contains report tag) (string-length tag))))
      (substring report start (string-contains report "</script>" start))))
  (test-assert "three.js r111, its GLTFLoader and OrbitControls are inlined"
    (and (string-contains report "REVISION=\"111\"") (string-contains report "exports.GLTFLoader = GLTFLoader")
         (string-contains report "exports.OrbitControls = OrbitControls")))
  (test-assert "no external resource" (not (or (string-contains report "src=\"http") (string-contains report "href=\"http")))))

(test-group "report-run and --report"
  (let ((again (temp-file "again.html")))
    (test-equal "returns the file" again (report-run out #:file again))
    (test-equal "report-run rebuilds the same report from the files" report (slurp again)))
  (let ((copy (temp-file "copy")))
    (mkdir copy)
    (for-each (lambda (f) (copy-file (string-append out "/" f) (string-append copy "/" f))) '("best.gp" "stats.tsv" "run.scm"))
    (let ((r (run-command (string-append (evomotion-binary) " --report " copy " 2>&1"))))
      (test-equal "evomotion --report DIR" 0 (car r))
      (test-equal "writes DIR/report.html, the same report" report (slurp (string-append copy "/report.html")))))
  (let ((copy (temp-file "from-checkpoint")))
    (mkdir copy)
    (mkdir (string-append copy "/checkpoints"))
    (for-each (lambda (f) (copy-file (string-append out "/" f) (string-append copy "/" f))) '("best.gp" "stats.tsv"))
    (for-each (lambda (f) (copy-file f (string-append copy "/checkpoints/" (basename f))))
              (list (car (checkpoint-files (string-append out "/checkpoints")))))
    (let ((text (slurp (report-run copy))))
      (test-assert "without run.scm: the task and settings from the checkpoint"
        (and (string-contains text "<h1>walk-task</h1>") (string-contains text "<th>pop</th><td>6</td>")))
      (test-assert "without run.scm: the wall time is not recorded" (string-contains text "<th>wall time</th><td>not recorded</td>"))))
  (let ((r (run-command (string-append (evomotion-binary) " --report 2>&1"))))
    (test-equal "--report without DIR: usage" 2 (car r)))
  (test-equal "a directory without stats.tsv" 'evomotion-usage-error (key-of (lambda () (report-run (temp-file "none")))))
  (test-assert "the message names report-run and the missing file"
    (let ((m (message-of (lambda () (report-run (temp-file "none"))))))
      (and (string-contains m "report-run") (string-contains m "stats.tsv"))))
  (let ((bad (temp-file "bad-stats")))
    (mkdir bad)
    (copy-file (string-append out "/best.gp") (string-append bad "/best.gp"))
    (call-with-output-file (string-append bad "/stats.tsv")
      (lambda (p) (display (string-append (car (string-split (slurp (string-append out "/stats.tsv")) #\newline))
                                          "\n0\t1.5\t(oops\t2\n") p)))
    (let ((c (condition-of (lambda () (report-run bad)))))
      (test-equal "a bad stats.tsv: a parse error" 'evomotion-parse-error (car c))
      (test-equal "at its line" 2 (list-ref (list-ref c 4) 1))))
  (let ((bad (temp-file "bad-run")))
    (mkdir bad)
    (for-each (lambda (f) (copy-file (string-append out "/" f) (string-append bad "/" f))) '("best.gp" "stats.tsv"))
    (call-with-output-file (string-append bad "/run.scm") (lambda (p) (display "(evomotion-run 1)\n(seconds)\n" p)))
    (let ((c (condition-of (lambda () (report-run bad)))))
      (test-equal "a bad run.scm: a parse error" 'evomotion-parse-error (car c))
      (test-equal "at the bad form's line" 2 (list-ref (list-ref c 4) 1)))))

(test-group "an expression task with #:threads 0"
  (let* ((dir (temp-file "expr"))
         (t (make-expression-task #:name 'report-expr #:fitness (lambda (c phase) 1.0))))
    (quietly (lambda () (evolve t #:pop 4 #:generations 1 #:out dir)))
    (test-equal "run.scm counts #:threads 0 as one per core" (current-processor-count)
      (assq-ref (read-run-info (string-append dir "/run.scm")) 'threads))
    (let ((text (slurp (string-append dir "/report.html"))))
      (test-assert "a report without a motion" (and (string-contains text "<h1>report-expr</h1>")
                                                    (not (string-contains text "motion-data"))))
      (test-assert "but with its program" (string-contains text "<div class=\"dof\">f ")))))

(test-exit "report")
