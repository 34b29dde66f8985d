;;; (evomotion viewer): seeing controllers: the live window, PNG snapshots, clips and plots.
;;;
;;;   (view c walk-task)                                   ; a window beside the REPL
;;;   (snapshot c walk-task "frame.png" #:step 400)        ; one frame as a PNG
;;;   (record c walk-task "walk.mp4" #:width 1280 #:height 720 #:fps 30)
;;;   (plot-history result "fitness.svg")                  ; best/mean/median fitness, size
;;;   (plot-series "runs.svg" gens `(("seed 1" . ,b1) ("seed 2" . ,b2)))  ; any lines
;;;   (sparkline '(1 2 4 8))                               ; "▁▂▄█"
;;;
;;; The window runs in the viewer's own thread (C++, no Scheme there): `view' hands it
;;; the controllers as C++ values and returns at once, so the REPL stays usable; closing the
;;; window never ends the REPL. The overlay's fitness and style points are computed here, on
;;; the Guile thread, with the task's own fitness procedures. Without a display, `view',
;;; `snapshot' and `record' raise an evomotion-error saying so (run under xvfb-run -a for
;;; files). See docs/viewer.md.
(define-module (evomotion viewer)
  #:use-module (evomotion primitives)
  #:use-module (evomotion config)
  #:use-module (evomotion errors)
  #:use-module (evomotion controllers)
  #:use-module (evomotion tasks)
  #:use-module (evomotion fitness)
  #:use-module (evomotion runs)
  #:use-module (evomotion plots)
  #:use-module (evomotion progress)
  #:use-module (srfi srfi-1)
  #:use-module (srfi srfi-11)
  #:export (view
            view-population
            view-close
            view-wait
            view-status
            show-now
            snapshot
            record)
  #:re-export (plot-history
               plot-series
               plot-run
               plot-runs
               sparkline))

;; The viewer primitives (the window, snapshots, clips) are defined with the plot primitives by
;; the viewer's init function, which (evomotion plots) loads.

;;; Captions: what the overlay says about a controller

(define (meta-ref controller key)
  "The metadata value KEY of CONTROLLER, or #f."
  (let ((entry (assq key (controller-meta controller))))
    (and entry (cdr entry))))

(define (name->string x)
  "X (a symbol, string or #f) as a string; #f is the empty string."
  (cond ((not x) "") ((symbol? x) (symbol->string x)) ((string? x) x)
        (else (call-with-output-string (lambda (p) (display x p))))))

(define* (caption controller task #:key generation fitness terms (label "") (phase #f))
  "The caption list (TASK GENERATION FITNESS TERMS LABEL NOTE) the primitives take. Without
#:fitness, the fitness and style-point terms are computed by running CONTROLLER on TASK and
scoring the run with the task's fitness at PHASE: by default the phase the controller's
metadata records (evolve writes the phase its generation was scored at, so the overlay shows
the fitness the log, the report and best.gp show), else 1.0 (style points in full); NOTE then
says which phase (\"phase 0.707\"), and the overlay shows it beside the fitness."
  (let* ((recorded (meta-ref controller 'phase))
         (phase (cond (phase phase)
                      ((and (real? recorded) (<= 0 recorded 1)) recorded)
                      (else 1.0))))
    (let-values (((f t) (if fitness
                            (values fitness (or terms '()))
                            (score-named "view" "the controller shown (for its caption)"
                                         (task-fitness task) (task-style-points task) (simulate controller task)
                                         phase))))
      (let ((g (or generation (meta-ref controller 'generation))))
        (list (name->string (task-name task))
              (and (exact-integer? g) (>= g 0) g)
              (and (real? f) f)
              (filter (lambda (p) (and (pair? p) (real? (cdr p)))) t)
              (name->string label)
              (if fitness "" (format #f "phase ~,3f" phase)))))))

(define (check-task task subr)
  "Raise a usage error unless TASK is a simulation task."
  (unless (and (task? task) (task-def task))
    (raise-usage-error subr "needs a simulation task, not ~s" task)))

;;; The live window

(define*/checked (view controllers task #:key generation fitness terms (label "") (index 0) (wait #f))
  "Show CONTROLLERS (a controller, or a list or vector of them, e.g. the best N of a
population, best first) playing TASK in the live window, and return at once: the window
runs in its own thread and the REPL stays usable. Keys: space pause, . and , single-step,
r restart, - and + slower and faster, n and p next and previous controller, f follow,
c reset the camera, h help, q or Esc close. The mouse orbits (drag), pans (right or
shift-drag) and zooms (wheel). The overlay shows the task, the generation (#:generation or
the controller's metadata), the fitness with its style-point terms (#:fitness and #:terms,
or computed by running the controller), the step and the exit reason. With #:wait #t, view
returns only when the window is closed (view-wait), e.g. at the end of a script. Raises an
evomotion-error without a display."
  (check-task task "view")
  (let* ((cs (cond ((controller? controllers) (list controllers))
                   ((vector? controllers) (vector->list controllers))
                   (else controllers))))
    (unless (and (list? cs) (pair? cs) (every controller? cs))
      (raise-usage-error "view" "needs a controller or a non-empty list of controllers, not ~s" controllers))
   (let ((single? (null? (cdr cs))))
    (%view cs (task-def task)
           (map (lambda (c i)
                  (caption c task #:generation generation
                           #:fitness (and single? fitness) #:terms (and single? terms)
                           #:label (if single? label
                                       (format #f "~a~a of ~a" (if (string-null? (name->string label)) "best "
                                                                   (string-append (name->string label) " "))
                                               (+ i 1) (length cs)))))
                cs (iota (length cs)))
           index)
    (when wait (view-wait)))))

(define (finite-real? x)
  "True for a real number that is neither infinite nor NaN."
  (and (real? x) (not (inf? x)) (not (nan? x))))

(define*/checked (view-population population fitness task #:key (best 5) generation)
  "View the BEST fittest controllers of POPULATION (a vector or list) whose fitness values are
FITNESS (same order; non-finite values count as worst), best first; n cycles through them."
  (let* ((pop (if (vector? population) (vector->list population) population))
         (fit (if (vector? fitness) (vector->list fitness) fitness))
         (ranked (sort (map cons fit pop)
                       (lambda (a b)
                         (let ((x (car a)) (y (car b)))
                           (cond ((not (finite-real? x)) #f)
                                 ((not (finite-real? y)) #t)
                                 (else (> x y)))))))
         (top (list-head ranked (min best (length ranked)))))
    (view (map cdr top) task #:generation generation)))

(define (view-close)
  "Close the live window if it is open (the REPL and any run go on)."
  (%view-close))

(define*/checked (view-wait #:key (timeout #f))
  "Wait until the live window is closed (q or Esc in the window, its close button, or
view-close from another thread) and return #t; #f if #:timeout seconds (a non-negative real)
pass first. Returns #t at once when no window is open. For scripts that end with a view: the
window closes when the program exits."
  (unless (or (not timeout) (and (real? timeout) (>= timeout 0)))
    (raise-usage-error "view-wait" "#:timeout must be #f or a non-negative number of seconds, not ~s" timeout))
  (let ((deadline (and timeout (+ (get-internal-real-time)
                                  (* timeout internal-time-units-per-second)))))
    (let loop ()
      (cond ((not (assq-ref (%view-status) 'open)) #t)
            ((and deadline (>= (get-internal-real-time) deadline)) #f)
            (else (usleep 50000) (loop))))))

(define (view-status)
  "The live window's state: an alist with open, entry, entries, frame, paused and speed."
  (%view-status))

(define show-now-warned? #f)  ; #t once show-now has warned about a missing display

(define*/checked (show-now controller task #:key generation fitness terms (label ""))
  "Show CONTROLLER on TASK in the live window now, replacing what it shows (opening it if it
was closed), and return #t; for an evolve loop's #:view. Never raises for a missing display:
it warns once on the current error port and returns #f."
  (catch 'evomotion-error
    (lambda ()
      (view controller task #:generation generation #:fitness fitness #:terms terms #:label label)
      #t)
    (lambda (key subr message args . rest)
      (unless show-now-warned?
        (set! show-now-warned? #t)
        (format (current-error-port) "warning: no viewer: ~a~%" (apply format #f message args)))
      #f)))

;;; Files

(define*/checked (snapshot controller task file #:key (step 0) (width 640) (height 360) generation fitness terms
                   (label "") (overlay #t))
  "Replay CONTROLLER on TASK and write simulation step #:step (default 0) to FILE as a
#:width x #:height PNG (default 640 x 360), the camera looking at the root. With #:overlay #f
the picture has no text. Returns the run record. Works without a screen under xvfb-run -a."
  (check-task task "snapshot")
  (%snapshot controller (task-def task) file width height step
             (if overlay
                 (caption controller task #:generation generation #:fitness fitness #:terms terms #:label label)
                 (list "" #f #f '() "" ""))))

(define*/checked (record controller task file #:key (width 1280) (height 720) (fps 30) generation fitness terms
                 (label "") (overlay #t) (progress #t))
  "Replay CONTROLLER on TASK and write a clip to FILE by piping raw frames to ffmpeg: one
frame per 1/#:fps seconds of simulated time (default 30; steps are 0.009 s), #:width x
#:height pixels (default 1280 x 720). .mp4 is H.264, .gif gets a palette. With #:progress #t
(the default) it prints a line when it starts, a bar of the frames encoded so far while it
works (on a terminal), and a line when the file is written; #:progress #f prints nothing; a
procedure (DONE TOTAL) is called instead with the frames written and the frames in all, at
least once at the start and once at the end. Returns the run record. Works without a screen
under xvfb-run -a."
  (check-task task "record")
  (unless (or (boolean? progress) (procedure? progress))
    (raise-usage-error "record" "#:progress must be #t, #f or a procedure (DONE TOTAL), not ~s" progress))
  (let* ((port (current-output-port))
         (start (get-internal-real-time))
         (talk? (eq? progress #t))
         (report (cond ((procedure? progress) progress)
                       (talk? (frame-bar port))
                       (else #f))))
    (%require-display)   ; no "encoding" line before the no-display error
    (when talk?
      (format port "record: replaying and encoding ~a (~ax~a, ~a fps)...~%" file width height fps)
      (force-output port))
    (let ((run (%record controller (task-def task) file width height fps
                        (if overlay
                            (caption controller task #:generation generation #:fitness fitness #:terms terms
                                     #:label label)
                            (list "" #f #f '() "" ""))
                        report)))
      (when talk?
        (format port "record: wrote ~a: ~,1f s of motion (~a steps) in ~,1f s~%" file
                (* (run-steps run) (assq-ref (task-settings task) 'step)) (run-steps run)
                (/ (- (get-internal-real-time) start) 1.0 internal-time-units-per-second)))
      run)))

(define (frame-bar port)
  "A progress procedure (DONE TOTAL) drawing a bar of a clip's frames on PORT, rewritten in
place and erased at the end, or #f when PORT is not a terminal."
  (and (false-if-exception (isatty? port))
       (lambda (done total)
         (let* ((width 30) (filled (if (zero? total) width (quotient (* width done) total))))
           (format port "\r  encoding [~a~a] ~a/~a frames" (make-string filled #\#)
                   (make-string (- width filled) #\space) done total)
           (when (= done total) (format port "\r~a\r" (make-string (+ width 40) #\space)))
           (force-output port)))))

;; evolve's #:view #t: the loop calls this hook with each generation's best.
(set-generation-view!
 (lambda (best task generation fitness terms)
   (show-now best task #:generation generation #:fitness fitness #:terms terms)))
