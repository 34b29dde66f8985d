;;; examples/gallery/track-trace.scm: replays a controller on the gallery's tracking task and
;;; prints, every 0.5 s, the figure's hip height, lean, right knee and left hip beside the
;;; clip's, then the steps each body spent on the ground. The figures of docs/gallery.md and
;;; docs/experiments.md ("Humanoid standing and tracking") about how a tracker moves come from it.
;;;
;;;   build/bin/evomotion examples/gallery/track-trace.scm [CONTROLLER.gp [FRICTION-MODEL]]
;;;
;;; CONTROLLER defaults to examples/gallery/track.gp, FRICTION-MODEL to track-task's coulomb;
;;; force-limit replays the trackers evolved before track-task took Coulomb friction
;;; (docs/experiments.md, "Humanoid standing and tracking").
(use-modules (evomotion) (ice-9 format) (srfi srfi-1))

(define here (dirname (canonicalize-path (car (command-line)))))
(load (string-append here "/track-task.scm"))

(define file (if (> (length (command-line)) 1) (cadr (command-line)) (string-append here "/track.gp")))
(define channels
  '("(pos y hips)" "(ref pos y hips)" "(pitch hips)" "(ref pitch hips)" "(roll hips)" "(ref roll hips)"
    "(angle x rightknee)" "(ref x rightknee)" "(angle x lefthip)" "(ref x lefthip)"))
(define friction-model (string->symbol (if (> (length (command-line)) 2) (caddr (command-line)) "coulomb")))
(unless (memq friction-model '(force-limit coulomb))
  (format (current-error-port) "track-trace.scm: FRICTION-MODEL must be force-limit or coulomb, not ~a~%" friction-model)
  (exit 2))
(define run (simulate (read-controller file)
                      (task-with humanoid-track-task #:trace channels #:friction-model friction-model)))

(format #t "~a: ~a steps, ~a; mean joint error ~,4f rad, mean root distance ~,4f m, replay hash ~a~%"
        file (run-steps run) (run-exit-reason run) (run-pose-error run) (run-root-error run)
        (run-trajectory-hash run))
(format #t "    t  hips y  clip   pitch  clip   roll   clip   r.knee clip   l.hip  clip~%")
(do ((i 0 (+ i 55))) ((>= i (run-steps run)))
  (format #t "~5,2f ~{~7,2f~}~%" (* i 0.009) (map (lambda (c) (vector-ref (run-trace run c) i)) channels)))
(format #t "steps on the ground:~{ ~a~}~%"
        (filter-map (lambda (body steps) (and (> steps 0) (format #f "~a ~a" body steps)))
                    (creature-bodies (task-creature humanoid-track-task)) (run-ground-contacts run)))
