;;; tools/compile-modules.scm: compiles the (evomotion) modules to Guile bytecode at build time
;;; (scheme/CMakeLists.txt, docs/scheme.md "Compiled modules"). Run by the evomotion executable,
;;; which has the extension linked in, so it works in every build the executable runs in:
;;;
;;;   build/bin/evomotion tools/compile-modules.scm SOURCE-DIR OUTPUT-DIR MODULE.scm...
;;;
;;; Each SOURCE-DIR/MODULE.scm becomes OUTPUT-DIR/MODULE.go (Guile writes it to a temporary
;;; name and renames it), which Guile loads in place of the source when OUTPUT-DIR is on
;;; %load-compiled-path and the .go is newer than the source. Without warnings: they are the
;;; compiler's, for the developers, who get them from `guild compile -W3`.
(use-modules (system base compile) (ice-9 format))

(define (mkdir-p dir)
  (unless (or (string-null? dir) (file-exists? dir))
    (mkdir-p (dirname dir))
    (mkdir dir)))

(define (compile-all source-dir output-dir modules)
  (for-each (lambda (rel)
              (let ((source (string-append source-dir "/" rel))
                    (output (string-append output-dir "/" (string-drop-right rel 4) ".go")))
                (unless (string-suffix? ".scm" rel)
                  (format (current-error-port) "compile-modules: ~a is not a .scm file~%" rel)
                  (exit 2))
                (mkdir-p (dirname output))
                (compile-file source #:output-file output #:opts '() #:warning-level 0)))
            modules))

(let ((args (cdr (command-line))))
  (when (< (length args) 3)
    (format (current-error-port) "usage: evomotion tools/compile-modules.scm SOURCE-DIR OUTPUT-DIR MODULE.scm...~%")
    (exit 2))
  (compile-all (car args) (cadr args) (cddr args)))
