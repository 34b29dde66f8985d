;;; (evomotion repl): evomotion's REPL (docs/scheme.md, "The REPL"), installed by the
;;; executable's REPL and by (install-evomotion-repl!) in a plain guile's:
;;;   - an evomotion error (evomotion-usage-error, -parse-error, -error) prints its message
;;;     without Guile's internal frame and leaves you at the same prompt, with your definitions;
;;;     other errors enter Guile's error level ([1]>), whose message says how to leave it;
;;;   - ,q at the top level asks before it quits (Ctrl-D quits at once); at an error level it
;;;     leaves that level, as in Guile;
;;;   - ,evomotion (also ,help evomotion) lists the main entry points;
;;;   - a procedure of evomotion's with keywords prints with its arguments,
;;;     #<procedure evolve (task #:key pop generations ...)>, not #<procedure evolve args>.
(define-module (evomotion repl)
  #:use-module (system repl common)
  #:use-module (system repl command)
  #:use-module (system repl debug)
  #:use-module (ice-9 format)
  #:use-module (ice-9 rdelim)
  #:use-module (srfi srfi-1)
  #:use-module (evomotion errors)
  #:use-module ((evomotion config) #:select (%evomotion-doc-dir))
  #:export (install-evomotion-repl!
            evomotion-entry-points))

(define (frame-in-boot-9? frame)
  (let ((source (frame-source frame)))
    (and source (string? (cadr source)) (string-suffix? "ice-9/boot-9.scm" (cadr source)))))

(define (user-stack)
  "The stack of the error being handled, without the frames of this handler and of boot-9's
raise-exception and throw (Guile's own, which the message would otherwise name)."
  (let* ((tag (and (pair? (fluid-ref %stacks)) (cdr (fluid-ref %stacks))))
         (frames (narrow-stack->vector (make-stack #t) 3 tag 0 (and tag 1)))
         (skip (let loop ((i 0))
                 (if (and (< i (vector-length frames)) (frame-in-boot-9? (vector-ref frames i)))
                     (loop (+ i 1))
                     i))))
    (if (< skip (vector-length frames))
        (vector-copy frames skip)
        frames)))

(define (error-level-message stack key args)
  "The message of a Guile error: its text at its innermost frame outside boot-9."
  (call-with-output-string
    (lambda (port)
      (print-exception port (and (< 0 (vector-length stack)) (vector-ref stack 0)) key args))))

(define (evomotion-on-error key . args)
  "The REPL's on-error handler: an evomotion error prints its message and returns (the REPL
stays at its level); any other error enters Guile's error level as Guile's 'debug does."
  (if (evomotion-error? (cons key args))
      (let ((port (current-error-port)))
        (force-output (current-output-port))
        (display "evomotion: " port)
        (print-exception port #f key args)
        (force-output port))
      (let* ((stack (user-stack))
             (debug (make-debug stack 0 (error-level-message stack key args))))
        (display (error-level-message stack key args))
        (format #t "Entering error level [~a]: ,bt shows the backtrace, ,q (or Ctrl-D) leaves this level.~%"
                (+ 1 (length (fluid-ref *repl-stack*))))
        ((@ (system repl repl) start-repl) #:debug debug))))

;; Procedures of evomotion made by define*/checked keep their real arguments in the arglist
;; property (their compiled form takes ARGS, which Guile would print).
(define (arglist-text proc)
  (let ((arglist (procedure-property proc 'arglist)))
    (and (list? arglist) (= (length arglist) 5)
         (let ((required (car arglist)) (optional (cadr arglist)) (keywords (caddr arglist)))
           (call-with-output-string
             (lambda (port)
               (format port "(~{~a~^ ~}" required)
               (unless (null? optional) (format port " #:optional~{ ~a~}" optional))
               (unless (null? keywords)
                 (format port " #:key~{ ~a~}" (map (lambda (k) (keyword->symbol (if (pair? k) (car k) k))) keywords)))
               (display ")" port)))))))

(define (evomotion-print repl value)
  "The REPL's print option: a procedure with an evomotion argument list prints with it."
  (let ((text (and (procedure? value) (procedure-name value) (arglist-text value))))
    (if text
        (format #t "#<procedure ~a ~a>~%" (procedure-name value) text)
        (begin (write value) (newline)))))

(define evomotion-entry-points
  ;; (USAGE . WHAT): what ,evomotion lists.
  '(("(evolve TASK #:pop 500 #:generations 50 #:seed 1 #:out DIR ...)" . "evolve controllers for TASK; a result")
    ("(resume DIR)" . "continue the run checkpointed in DIR")
    ("(result-best R)  (result-best-fitness R)  (result-history R)" . "the last generation's best, its fitness, per-generation stats")
    ("(result-best-ever R)  (result-best-ever-fitness R)" . "the best seen in any generation (the hall of fame)")
    ("(evaluate C [TASK])" . "score one controller or .gp file: fitness, distance, exit, steps")
    ("(simulate C TASK)" . "one episode: a run record (run-steps, run-exit-reason, ...)")
    ("(read-controller FILE)  (write-controller C FILE)" . "controllers as .gp text")
    ("walk-task balance-task stand-task (track-task BVH) (humanoid-walk-task)" . "tasks; (task-with TASK #:KEY VALUE ...) changes one")
    ("(bvh->creature FILE #:limits FILE)  (deepmimic-humanoid)" . "figures of your own")
    ("(evomotion-data-file \"mocap/mocapbank-walk.bvh\")" . "the data evomotion ships")
    ("(view C TASK)  (record C TASK \"clip.mp4\")" . "watch or film a controller")
    ("(random-controller TASK)  (make-controller ALIST)" . "controllers by hand")))

(define (show-entry-points)
  (format #t "evomotion's main entry points (,describe NAME shows a procedure's keywords and defaults):~%")
  (for-each (lambda (e) (format #t "  ~a~%      ~a~%" (car e) (cdr e))) evomotion-entry-points)
  (format #t "Tutorial: ~a/tutorial.md; reference: ~a/scheme.md.~%" %evomotion-doc-dir %evomotion-doc-dir)
  (format #t "An evomotion error is printed and leaves you at this prompt. Another error enters an error~%")
  (format #t "level ([1]>): ,q or Ctrl-D leaves it. At the top level ,q asks before it quits; Ctrl-D quits.~%"))

(define-meta-command ((evomotion evomotion) repl)
  "evomotion
List evomotion's main entry points, and how errors and quitting work."
  (show-entry-points))

(define-meta-command (quit repl)
  "quit
Leave this error level; at the top level, quit the REPL after asking (Ctrl-D quits at once)."
  (if (repl-debug repl)
      (throw 'quit)
      (begin
        (display "Quit evomotion? Every definition of this session is lost. [y/N] ")
        (force-output)
        (let ((answer (read-line)))
          (if (and (string? answer) (member (string-trim-both answer) '("y" "Y" "yes")))
              (throw 'quit)
              (display "Not quitting.\n"))))))

(define (install-evomotion-repl!)
  "Install evomotion's REPL behaviour (docs/scheme.md, \"The REPL\") for the REPLs started from
now on and the one running, if any: evomotion errors printed without entering an error level,
procedures printed with their arguments, ,q asking at the top level, ,evomotion. The evomotion
executable's REPL has it already; in a plain guile, (use-modules (evomotion repl)) and call it."
  (repl-default-option-set! 'print evomotion-print)
  ;; on-error's setter takes only Guile's symbols; the option itself takes a procedure
  ;; (system repl error-handling calls it with the key and arguments).
  (let ((entry (assq 'on-error (@@ (system repl common) repl-default-options))))
    (set-car! (cdr entry) evomotion-on-error))
  (for-each (lambda (repl)
              (repl-option-set! repl 'print evomotion-print)
              (let ((entry (assq 'on-error (repl-options repl))))
                (set-car! (cdr entry) evomotion-on-error)))
            (fluid-ref *repl-stack*)))
