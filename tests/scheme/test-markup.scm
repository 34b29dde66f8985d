;;; Issue 35, item 16: every SVG and HTML writer escapes the text it writes. Hostile text
;;; (lineage metadata, task, DOF and style term names, statuses, labels, titles) goes into
;;; plot-lineage, plot-series, write-run-report and the (evomotion markup) escape; each output
;;; must hold the text as text. Leaves the outputs in markup-run/ in the working directory
;;; (build/tests/scheme), which the browser test (tests/js/check-no-script.js) opens in
;;; headless Chromium to check that no script ran.
(use-modules (srfi srfi-64) (srfi srfi-1) (ice-9 textual-ports) (evomotion) (evomotion markup) (harness))

(test-begin "markup")

(define (slurp file) (call-with-input-file file get-string-all #:encoding "UTF-8"))

;; Each payload sets window.__pwned if it runs, as a script, an event handler on a parsed
;; element or an attribute break-out; the browser test also fails on any dialog.
(define payloads
  '("</title><script>window.__pwned='title';alert(1)</script>"
    "<script>window.__pwned='script'</script>"
    "<img src=x onerror=\"window.__pwned='img'\">"
    "\" onload=\"window.__pwned='attr'\" x=\""
    "' onload='window.__pwned=1' x='"
    "</text><svg onload=\"window.__pwned='svg'\"></svg>"
    "]]><script>window.__pwned='cdata'</script>"
    "</pre></td></table><script>window.__pwned='html'</script>"))

(define hostile (string-join payloads " "))
(define dir (string-append (getcwd) "/markup-run"))
(unless (file-exists? dir) (mkdir dir))
(for-each (lambda (f) (delete-file (string-append dir "/" f)))
          (filter (lambda (f) (not (member f '("." ".."))))
                  (let ((d (opendir dir))) (let loop ((acc '())) (let ((e (readdir d))) (if (eof-object? e) (begin (closedir d) acc) (loop (cons e acc))))))))

(define (no-raw-payload? text)
  "True if no payload's markup reaches TEXT unescaped."
  (not (any (lambda (m) (string-contains text m))
            '("<script" "<img" "<svg onload" "onload=\"" "onload='" "onerror=\"" "]]>"))))

(test-group "markup"
  (test-equal "&<>\"' as references" "&amp;&lt;&gt;&quot;&#39;" (markup "&<>\"'"))
  (test-equal "controls XML cannot hold as U+FFFD, tab and newline kept"
    (string #\a #\xfffd #\tab #\newline #\xfffd) (markup (string #\a #\x1 #\tab #\newline #\x1b)))
  (test-equal "any object, displayed" "(a &lt;b&gt;)" (markup '(a <b>))))

(test-group "plot-lineage"
  ;; a champion's lineage metadata, as a .gp file of anyone's could carry it
  (let* ((ops (operator-set '(+ -) #:inputs '(x)))
         (c (make-controller `((f . ,(string->genome "x" ops)))
                             #:creature 'expression
                             ;; the operator a symbol a .gp file can hold
                             #:meta `((lineage . ((1 0 ,(string->symbol "</title><script>window.__pwned=9</script>")
                                                     0 -1 0 0 0 0 2.5)
                                                  (0 0 seed -1 -1 0 0 0 0 1.5))))))
         (file (string-append dir "/lineage.svg")))
    (test-equal file (plot-lineage c file #:title hostile))
    (let ((text (slurp file)))
      (test-assert "the operator is text" (string-contains text "&lt;/title&gt;&lt;script&gt;window.__pwned=9"))
      (test-assert "no payload is markup" (no-raw-payload? text)))))

(test-group "plot-series"
  (let ((file (string-append dir "/series.svg")))
    (plot-series file '(0 1 2) `((,hostile . (1 2 3)) (,(string->symbol hostile) . (3 2 1)))
                 #:title hostile #:x-label hostile #:y-label hostile)
    (test-assert "no payload is markup" (no-raw-payload? (slurp file)))))

(test-group "write-run-report"
  (let* ((task (make-expression-task #:name (string->symbol hostile) #:inputs '(x)
                                     #:dofs (list (string->symbol "</pre><script>window.__pwned=7</script>"))
                                     #:operators '(+ -) #:fitness (lambda (c p) 0)))
         (best (make-controller (map (lambda (d) (cons d (string->genome "x" (task-operators task)))) (task-dofs task))
                                #:creature 'expression #:meta `((fitness . 1.0))))
         (history (map (lambda (g) `((generation . ,g) (best . 1.0) (mean . 0.5) (median . 0.5) (mean-size . 3)
                                     (best-size . 1) (distinct . 4)
                                     (terms . ((,(string->symbol hostile) . 0.1)))))
                       '(0 1 2)))
         (file (string-append dir "/report.html")))
    (write-run-report file #:task task #:history history #:best best #:status hostile
                      #:settings `((pop . ,hostile) (,(string->symbol hostile) . ,hostile)))
    (let ((text (slurp file)))
      (test-assert "the task name is text" (string-contains text "&lt;/title&gt;&lt;script&gt;"))
      ;; the report's own scripts (none without a 3D view) are the only <script> elements
      (test-assert "no payload is markup" (no-raw-payload? text)))))

(test-exit "markup")
