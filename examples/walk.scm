;;; examples/walk.scm: the default run (thesis 6.1). The Sims creature learns to move along +Z
;;; on the ground plane, scored by appendix A's fitness with default-style-points phased in (the
;;; tuned defaults of docs/tuning.md; thesis-walk-task is the thesis's own setup).
;;;
;;;   build/bin/evomotion examples/walk.scm [--pop N] [--generations N] [--seed N]
;;;                                         [--max-steps N] [--threads N]
;;;                                         [--bvh FILE [--limits FILE] [--fallen F|off]]
;;;                                         [--friction-model force-limit|coulomb]
;;;                                         [--out DIR] [--overwrite | --resume] [--help]
;;;
;;; --friction-model: coulomb (walk-task's and every task's default: friction 1 times the
;;; contact's load, so a foot holds by its weight) or force-limit (ODE's own: at most 1 N per
;;; contact and direction whatever the load, on which contacts skate; docs/sim.md, "Friction").
;;; With --bvh the figure is that BVH file's (bvh->creature, with the limits sidecar if given)
;;; instead of the Sims creature, on the same task (its scales: docs/sim.md, "Scales of a figure"),
;;; plus the fallen exit walk-task leaves off: the run ends when the root drops below F (default
;;; 0.4) of the standing height or, for a figure with feet, a body other than a foot touches the
;;; ground, so that a figure cannot crawl or lie its way to a score (--fallen off: walk-task as
;;; it is). With --bvh the figure also has the balance sensors (foot contacts, the root's lean
;;; and velocity, the centre of mass against the feet) and, if it has two feet, the gait sensors
;;; ((stance), (state-time), every body's (pitch B) (roll B) (yaw B), (com-stance x|z),
;;; (com-stance-vel x|z): docs/sim.md, "Gait sensors"), all of them terminals evolution draws.
;;; A figure with other than two feet (the toe rig's four) gets the balance sensors only, and
;;; the script says so.
;;; The defaults are small, so that `make run' finishes in well under two minutes on two
;;; cores; the thesis's own run is --pop 500 --generations 50. Writes DIR (default out/walk):
;;; best.gp, best.bvh, report.html, stats.tsv, ... and DIR/checkpoints/. Run again with the same
;;; --out, it stops at once naming the run there: --resume continues it (--generations N to
;;; extend it), --overwrite replaces it. Every example takes --help, --out DIR, --overwrite and
;;; --resume the same way ((evomotion script), docs/scheme.md "Example scripts").
(use-modules (evomotion) (ice-9 format))

(define options
  (script-options "walk.scm" "The default run: a figure learns to walk along +Z (walk-task)."
                  `((pop "N" count 200 "population size")
                    (generations "N" count 15 "generations")
                    (seed "N" natural 1 "the run's seed")
                    (max-steps "N" count 2500 "simulation steps per episode")
                    (threads "N" natural 0 "simulation threads (0: one per core)")
                    (islands "N" count 1 "islands of pop / N individuals, migrating every 5 generations (docs/evolution.md)")
                    (bvh "FILE" string #f "a BVH figure instead of the Sims creature")
                    (limits "FILE" string #f "the BVH figure's limits sidecar (with --bvh)")
                    (fallen "F|off" ("a fraction in (0, 1] or off"
                                     . ,(lambda (v) (let ((f (string->number v)))
                                                      (cond ((string=? v "off") 'off)
                                                            ((and f (real? f) (> f 0) (<= f 1)) f)
                                                            (else #f)))))
                            0.4 "with --bvh: the run ends when the root drops below F of the standing height")
                    (friction-model "MODEL" (force-limit coulomb) coulomb "how friction 1 bounds each contact"))
                  #:out "out/walk"))

(define out (script-out options))
(define bvh (script-option options 'bvh))
(when (and (script-option options 'limits) (not bvh))
  (script-fail options "--limits needs --bvh FILE"))
(when (and (script-option-given? options 'fallen) (not bvh))
  (script-fail options "--fallen needs --bvh FILE"))
(define fallen (let ((f (script-option options 'fallen))) (and (not (eq? f 'off)) f)))
(define friction-model (script-option options 'friction-model))
(define task
  (if bvh
      (let* ((limits (script-option options 'limits))
             ;; The gait sensors need two feet (docs/sim.md, "Gait sensors"): without them the
             ;; first call is an error, and the figure is built without the gait sensors.
             (with-gait (catch 'evomotion-usage-error
                          (lambda () (bvh->creature bvh #:limits limits #:gait-sensors #t))
                          (lambda _ #f)))
             (gait? (and with-gait #t))
             (figure (or with-gait (bvh->creature bvh #:limits limits)))
             (feet (creature-feet figure)))
        (unless gait?
          (format #t "walk.scm: ~a has ~a feet ~a, the gait sensors need two: balance sensors only~%"
                  (creature-name figure) (length feet) feet))
        (task-with walk-task #:max-steps (script-option options 'max-steps) #:creature figure #:friction-model friction-model
                   #:settings `((balance-sensors . #t)
                                ,@(if fallen
                                      (if (null? feet)
                                          `((fallen . ,fallen))
                                          `((fallen ,fallen contact)))
                                      '()))))
      (task-with walk-task #:max-steps (script-option options 'max-steps) #:friction-model friction-model)))

(define result
  (script-evolve options task
                 #:pop (script-option options 'pop)
                 #:generations (script-option options 'generations)
                 #:seed (script-option options 'seed)
                 #:threads (script-option options 'threads)
                 #:islands (script-option options 'islands)))

(let ((run (result-best-run result)))
  (format #t "best fitness ~,4f: ~a steps, ended ~a, final position ~a, replay hash ~a~%"
          (result-best-fitness result) (run-steps run) (run-exit-reason run) (run-final-position run)
          (run-trajectory-hash run)))
