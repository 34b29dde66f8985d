;;; (evomotion markup): the one escape every SVG and HTML writer applies to the text it
;;; writes (plots, lineage, ablation, the run and archive reports). Text from files a run
;;; did not write itself (lineage metadata, task and DOF names, style term names, statuses)
;;; must never be read as markup: docs/reliability.md, "Injection".
(define-module (evomotion markup)
  #:export (markup))

(define (markup text)
  "TEXT (a string, or any object, displayed) as text safe in XML, SVG and HTML, both as element
content and inside a quoted attribute value: &, <, >, \" and ' become character references, and
the characters XML 1.0 cannot hold (the C0 controls other than tab, newline and carriage return,
U+FFFE and U+FFFF) become U+FFFD, the replacement character."
  (let ((s (if (string? text) text (call-with-output-string (lambda (p) (display text p))))))
    (call-with-output-string
      (lambda (port)
        (string-for-each
         (lambda (c)
           (case c
             ((#\&) (display "&amp;" port))
             ((#\<) (display "&lt;" port))
             ((#\>) (display "&gt;" port))
             ((#\") (display "&quot;" port))
             ((#\') (display "&#39;" port))
             (else
              (let ((n (char->integer c)))
                (if (or (and (< n 32) (not (memv n '(9 10 13)))) (= n #xfffe) (= n #xffff))
                    (write-char #\xfffd port)
                    (write-char c port))))))
         s)))))
