;; evomotion run: written by evolve's #:out, read by report-run
(evomotion-run 1)
(seconds 2280.927685925)
(threads 2)
(status "complete")
(task humanoid-steady-walk-task)
(task-settings ((max-steps . 4000) (gravity . #(0.0 -9.81 0.0)) (step . 0.005) (scene . ground) (beam-height . 1.0) (beam-width . 2.0) (target . #f) (start-height . #f) (start-z . #f) (start-rotation . #f) (score-by . final-z) (max-height . #f) (inactivity . #f) (forward . #f) (horizontal . 0.3) (ground-contact . #f) (fallen 0.4 contact) (off-clip . #f) (clip-start . 0.0) (clip-velocities . #f) (starts . 1) (friction . 1.0) (friction-model . coulomb) (motor-gain . 20.0) (motor-fmax . 50.0) (constraints-fail . #f) (trace) (episode-seconds . #f) (solver . step) (nonfoot-contacts . 0) (balance-sensors . #f) (ref-velocities . #f) (pushes . #f) (push-seed . 1) (gait 0.2 1.0 right) (control . simbicon) (simbicon-torso-gains 1000.0 100.0)))
(settings ((pop . 500) (generations . 20) (seed . 3) (tournament . 10) (crossover . 0.9) (mutation . 0.1) (limit . size) (max-size . 200) (oversize . mixed) (elitism . 1) (selection . tournament) (init-min . 2) (init-max . 6) (crossover-dofs . 1) (mirror . #t)))
