;;; Creatures, tasks, simulate, export-bvh, random-controller.
(use-modules (srfi srfi-64) (srfi srfi-1) (ice-9 textual-ports) (ice-9 regex) (evomotion) (evomotion primitives) (harness))

(test-begin "tasks")

(define sims (sims-creature))
(define short-walk (task-with walk-task #:max-steps 300))

(test-group "creatures"
  (test-assert (creature? sims))
  (test-equal 'sims (creature-name sims))
  (test-equal '(left-shoulder-z left-shoulder-y left-elbow right-shoulder-z right-shoulder-y right-elbow)
    (creature-dofs sims))
  (test-equal '(root left-upper-arm left-forearm right-upper-arm right-forearm) (creature-bodies sims))
  (test-equal 2.0 (creature-height sims))
  (test-equal "inputs of a creature object and of its name agree" (creature-inputs 'sims) (creature-inputs sims))
  (test-equal "time, 5 bodies x 3 positions, 6 DOF angles" 22 (length (creature-inputs sims)))
  (test-equal 'time (car (creature-inputs sims)))
  (let ((bvh (bvh->creature (data-file "thesis-sims.bvh") #:limits (data-file "thesis-sims.limits")
                            #:name 'thesis-bvh)))
    (test-equal 'thesis-bvh (creature-name bvh))
    (test-assert "a BVH creature has DOFs" (pair? (creature-dofs bvh)))
    (test-assert "and is registered by name" (memq 'thesis-bvh (known-creatures)))
    (test-equal (creature-inputs bvh) (creature-inputs 'thesis-bvh))
    (let ((task (make-task #:creature bvh #:max-steps 50)))
      (test-equal (creature-dofs bvh) (task-dofs task))
      (test-equal 50 (run-steps (simulate (random-controller task #:seed 1) (task-with task #:constraints 'none))))))
  (test-equal "missing BVH file" 'evomotion-error
    (car (condition-of (lambda () (bvh->creature "/nonexistent.bvh"))))))

(test-group "tasks as values"
  (test-assert (task? walk-task))
  (test-equal 'walk-task (task-name walk-task))
  (test-equal 2500 (task-max-steps walk-task))
  (test-equal 'ground (assq-ref (task-settings walk-task) 'scene))
  (test-equal 'beam (assq-ref (task-settings balance-task) 'scene))
  (test-equal "thesis constraints on" '(2.0 (100 0.02) 0.2 0.3)
    (map (lambda (k) (assq-ref (task-settings walk-task) k)) '(max-height inactivity forward horizontal)))
  (test-eq (find-task 'walk-task) walk-task)
  (test-eq (find-task 'balance-task) balance-task)
  (test-equal "derived: only max-steps changes" 300 (task-max-steps short-walk))
  (test-equal "the original is unchanged" 2500 (task-max-steps walk-task))
  (test-equal (assq-ref (task-settings walk-task) 'forward) (assq-ref (task-settings short-walk) 'forward))
  (test-eq "fitness is kept" (task-fitness walk-task) (task-fitness short-walk))
  (let ((t (task-with walk-task #:constraints '(max-height (forward . 0.5)))))
    (test-equal 0.5 (assq-ref (task-settings t) 'forward))
    (test-equal 2.0 (assq-ref (task-settings t) 'max-height))
    (test-equal "unlisted constraints are off" #f (assq-ref (task-settings t) 'inactivity))
    (test-equal #f (assq-ref (task-settings t) 'horizontal)))
  (test-equal "'none" '(#f #f #f #f #f)
    (map (lambda (k) (assq-ref (task-settings (task-with walk-task #:constraints 'none)) k))
         '(max-height inactivity forward horizontal ground-contact)))
  (test-equal #(0.0 -3.0 0.0) (assq-ref (task-settings (task-with walk-task #:gravity -3)) 'gravity))
  (test-equal "unknown constraint" 'evomotion-usage-error
    (car (condition-of (lambda () (task-with walk-task #:constraints '(flying))))))
  (test-equal "bad max-steps" 'evomotion-usage-error
    (car (condition-of (lambda () (task-with walk-task #:max-steps -4)))))
  (let ((t (make-task #:operators '(+ - *) #:max-steps 10)))
    (test-equal '(+ - *) (operator-set-names (task-operators t)))
    (test-equal "operators get the creature's inputs" (creature-inputs sims)
      (operator-set-inputs (task-operators t))))
  (let ((t (make-task #:name 'test-registered #:max-steps 10)))
    (test-eq (find-task 'test-registered) t)))

(test-group "figures: scales, feet, fallen and the solver"
  (let ((toe (bvh->creature (data-file "toe-rig.bvh") #:limits (data-file "toe-rig.limits"))))
    (test-approximate "standing height of the whole rest pose" 1.76 (creature-height toe) 1e-9)
    (test-approximate 1.76 (creature-length toe) 1e-9)
    (test-equal '(l_foot l_toe r_foot r_toe) (creature-feet toe))
    (test-approximate "the Sims creature's arm span" 5.2 (creature-length sims) 1e-9)
    (test-equal '() (creature-feet sims))
    (test-equal "the toe rig can stand" #f (creature-stance-problem toe))
    (test-equal "no feet" (creature-stance-problem (bvh->creature (data-file "no-feet.bvh"))))
    (test-equal "a negative strength" 'wrong-type-arg
      (car (condition-of (lambda () (bvh->creature (data-file "toe-rig.bvh") #:strength -1)))))
    ;; Ball joints, de Leva's masses and torque per kg (docs/bvh.md, "Mass and strength rules").
    (let ((two (bvh->creature (data-file "toe-rig.bvh") #:name 'toe-two))
          (ball (bvh->creature (data-file "toe-rig.bvh") #:name 'toe-ball #:ball-joints #t
                               #:mass 'de-leva #:body-mass 70 #:torque 'per-kg)))
      (test-equal "three DOFs per three-channel joint, not two"
        (* 3/2 (length (creature-dofs two))) (length (creature-dofs ball)))
      (test-assert "hip yaw" (memq 'l_thigh-y (creature-dofs ball)))
      (test-approximate "de Leva's masses of 70 kg" 70.0 (creature-mass ball) 1e-9))
    (for-each
     (lambda (args)
       (test-equal (format #f "bvh->creature refuses ~s" args) 'wrong-type-arg
         (car (condition-of (lambda () (apply bvh->creature (data-file "toe-rig.bvh") args))))))
     '((#:mass cubes) (#:body-mass 70) (#:mass de-leva #:body-mass -1) (#:torque strong) (#:ball-joints 1)
       (#:fold "l_toe") (#:fold ("l_toe" 1)) (#:gait-sensors 1)))
    ;; Folding joints into their parents (docs/bvh.md, "Folding joints"): the synthetic
    ;; Mixamo-style rig's fingers, end joints and toe bases go, 65 bodies become 20.
    (let ((whole (bvh->creature (data-file "mixamo-rig.bvh") #:name 'mixamo-whole))
          (folded (bvh->creature (data-file "mixamo-rig.bvh") #:name 'mixamo-folded
                                 #:fold '("*Hand?*" "*_End" "*ToeBase") #:gait-sensors #t)))
      (test-equal 65 (length (creature-bodies whole)))
      (test-equal 20 (length (creature-bodies folded)))
      (test-equal "the folded rig's DOFs are the unfolded rig's on the joints that stay"
        (filter (lambda (d) (memq (string->symbol (car (string-split (symbol->string d) #\-)))
                                  (creature-bodies folded)))
                (creature-dofs whole))
        (creature-dofs folded))
      (test-equal 38 (length (creature-dofs folded)))
      (test-equal '(leftfoot rightfoot) (creature-feet folded))
      (test-approximate "the folded rig keeps the whole rig's mass" (creature-mass whole) (creature-mass folded) 1e-9)
      (test-assert "two feet: the gait sensors" (member '(stance) (creature-inputs folded)))
      ;; It tracks the full file's clip, and exports in the folded hierarchy, which reads back.
      (let* ((track (track-task (data-file "mixamo-rig.bvh") #:creature folded))
             (play (make-controller (map (lambda (d) (cons d (string->genome "0" (task-operators track))))
                                         (creature-dofs (task-creature track)))))
             (file (temp-file "mixamo-folded.bvh"))
             (run (export-bvh play track file))
             (back (bvh->creature file #:name 'mixamo-folded-back)))
        (test-equal "a track task of the folded figure runs the clip's 10 frames" 37 (run-steps run))
        (test-equal "the export has the folded hierarchy" (creature-bodies folded) (creature-bodies back))
        (test-equal (creature-dofs folded) (creature-dofs back))))
    (for-each
     (lambda (fold want)
       (let ((c (condition-of (lambda () (bvh->creature (data-file "mixamo-rig.bvh") #:fold fold)))))
         (test-assert (format #f "bvh->creature #:fold ~s: ~a" fold want)
           (and (string-contains (format #f "~a" c) "bvh->creature") (string-contains (format #f "~a" c) want)))))
     '(("Hips") ("*Hand?*" "LeftToe") ("Left[Hand"))
     '("matches the ROOT 'Hips'" "fold pattern \"LeftToe\" matches no joint" "bad joint name pattern"))
    (test-assert "the gait sensors need two feet (the toe rig has four)"
      (string-contains (format #f "~a" (condition-of (lambda () (bvh->creature (data-file "toe-rig.bvh") #:gait-sensors #t))))
                       "two feet"))
    (let ((t (task-with walk-task #:creature toe #:constraints '(horizontal (fallen 0.4 contact)))))
      (test-equal '(0.4 contact) (assq-ref (task-settings t) 'fallen))
      (test-equal "auto: QuickStep for a figure of 14 joints" 'auto (assq-ref (task-settings t) 'solver)))
    (let* ((walk (task-with walk-task #:creature toe #:max-steps 60))
           (still (make-controller (map (lambda (d) (cons d (string->genome "0" (task-operators walk)))) (creature-dofs toe))))
           (run (simulate still walk)))
      (test-equal "walk-task as it is: a BVH figure is not ended by max-height" 'completed (run-exit-reason run))
      (test-equal 60 (run-steps run))
      (test-assert "it stands" (> (vector-ref (run-final-position run) 1) 1.2))
      ;; export-bvh writes the rig's own hierarchy: its names, OFFSETs (metres) and channels.
      (let* ((file (temp-file "toe-export.bvh"))
             (_ (export-bvh still walk file))
             (text (call-with-input-file file get-string-all))
             (source (call-with-input-file (data-file "toe-rig.bvh") get-string-all))
             (hierarchy (lambda (t) (substring t 0 (string-contains t "MOTION"))))
             (words (lambda (t) (string-tokenize (hierarchy t)))))
        (test-assert "the source's ROOT" (string-contains text "ROOT Torso"))
        (test-equal "the source's hierarchy, word for word but for the numbers' spelling"
          (map (lambda (w) (let ((n (string->number w))) (if n (exact->inexact n) w))) (words source))
          (map (lambda (w) (let ((n (string->number w))) (if n (exact->inexact n) w))) (words text))))))
  (test-equal "fallen is not part of 'all" #f (assq-ref (task-settings walk-task) 'fallen))
  (test-equal 'auto (assq-ref (task-settings walk-task) 'solver))
  (test-equal 0.3 (assq-ref (task-settings (task-with walk-task #:constraints '((fallen . 0.3)))) 'fallen))
  (test-equal '(quickstep 50) (assq-ref (task-settings (task-with walk-task #:solver '(quickstep 50))) 'solver))
  (test-equal '(100 0.01 body-lengths)
    (assq-ref (task-settings (task-with walk-task #:constraints '((inactivity 100 0.01 body-lengths)))) 'inactivity))
  (test-equal "the contact clause needs feet" 'evomotion-usage-error
    (car (condition-of (lambda () (task-with walk-task #:constraints '((fallen 0.4 contact)))))))
  (test-equal "a bad solver" 'evomotion-usage-error
    (car (condition-of (lambda () (task-with walk-task #:solver 'fast)))))
  (test-equal "a bad fraction" 'evomotion-usage-error
    (car (condition-of (lambda () (task-with walk-task #:constraints '((fallen . 2))))))))

(test-group "simulate"
  (let* ((c (random-controller short-walk #:seed 4))
         (a (simulate c short-walk))
         (b (simulate c short-walk)))
    (test-assert (run-record? a))
    (test-assert "deterministic" (run=? a b))
    (test-equal (run-trajectory-hash a) (run-trajectory-hash b))
    (test-assert (<= 1 (run-steps a) 300))
    (test-assert (memq (run-exit-reason a) exit-reasons))
    (test-equal 5 (length (run-ground-contacts a)))
    (test-equal 300 (run-max-steps a))
    (test-equal "the start is the creature's rest pose" 1.0 (vector-ref (run-start-position a) 1))
    (test-assert "max >= min" (>= (vector-ref (run-max-position a) 1) (vector-ref (run-min-position a) 1))))
  (let* ((constant (make-controller (map (lambda (d) (cons d (string->genome "0.3"))) (creature-dofs sims))))
         (free (task-with walk-task #:max-steps 120 #:constraints 'none #:trace '(time (pos y root))))
         (run (simulate constant free)))
    (test-equal "without constraints a run lasts max-steps" 120 (run-steps run))
    (test-equal 'completed (run-exit-reason run))
    (test-equal '("time" "(pos y root)") (run-trace-names run))
    (test-equal 120 (vector-length (run-trace run '(pos y root))))
    (test-equal #f (run-trace run "(pos x root)")))
  (test-equal "a controller for another creature" 'evomotion-usage-error
    (car (condition-of (lambda ()
                         (simulate (make-controller `((hip . ,(string->genome "1"))) #:creature 'expression) walk-task))))))

(test-group "balance task"
  (let ((run (simulate (random-controller balance-task #:seed 2) (task-with balance-task #:max-steps 200))))
    (test-equal "starts on the beam" #(0.0 1.0 0.0) (run-scene-offset run))
    (test-equal 2.0 (vector-ref (run-start-position run) 1))))

(test-group "random-controller and export-bvh"
  (let ((a (random-controller walk-task #:seed 9))
        (b (random-controller walk-task #:seed 9))
        (c (random-controller walk-task #:seed 10)))
    (test-assert (controller=? a b))
    (test-assert (not (controller=? a c)))
    (test-equal (creature-dofs sims) (controller-dofs a))
    (let* ((file (temp-file "walk.bvh"))
           (run (export-bvh a short-walk file)))
      (test-assert "same run as simulate" (run=? run (simulate a short-walk)))
      (test-assert "a BVH file" (string-prefix? "HIERARCHY" (call-with-input-file file get-string-all))))
    ;; The frame rate: 30 fps by default, #:fps N, or every #:stride-th step.
    (let* ((frames (lambda (file)
                     (let* ((text (call-with-input-file file get-string-all))
                            (line (lambda (key)
                                    (let* ((at (+ (string-contains text key) (string-length key)))
                                           (end (string-index text #\newline at)))
                                      (string->number (string-trim-both (substring text at end)))))))
                       (cons (line "Frames:") (line "Frame Time:")))))
           (steps (run-steps (simulate a short-walk)))
           (default (temp-file "default.bvh")) (f24 (temp-file "f24.bvh")) (s3 (temp-file "s3.bvh")))
      (export-bvh a short-walk default)
      (export-bvh a short-walk f24 #:fps 24)
      (export-bvh a short-walk s3 #:stride 3)
      (test-equal "30 fps by default: a frame per 1/30 s up to the last step"
        (+ 1 (inexact->exact (floor (+ 1e-9 (* steps 0.009 30))))) (car (frames default)))
      (test-approximate "30 fps by default: Frame Time 1/30" (/ 1.0 30) (cdr (frames default)) 1e-12)
      (test-approximate "#:fps 24: Frame Time 1/24" (/ 1.0 24) (cdr (frames f24)) 1e-12)
      (test-equal "#:stride 3: every third step" (+ 1 (quotient steps 3)) (car (frames s3)))
      (test-approximate "#:stride 3: Frame Time 3 steps" 0.027 (cdr (frames s3)) 1e-12)
      (test-equal "not both" 'evomotion-usage-error
        (car (condition-of (lambda () (export-bvh a short-walk f24 #:fps 24 #:stride 2)))))
      (test-equal "a bad rate" 'evomotion-usage-error
        (car (condition-of (lambda () (export-bvh a short-walk f24 #:fps 0))))))))

(test-group "tuned defaults and the thesis's tasks (docs/tuning.md)"
  (let ((s (task-settings walk-task)))
    (test-equal 1.0 (assq-ref s 'friction))
    (test-equal 20.0 (assq-ref s 'motor-gain))
    (test-equal 50.0 (assq-ref s 'motor-fmax)))
  (test-equal '(+ - * / abs iflz > < sin cos) (operator-set-names (task-operators walk-task)))
  (test-equal (operator-set-names (task-operators walk-task)) (operator-set-names (task-operators balance-task)))
  (test-assert (operator-set=? default-operators (task-operators walk-task)))
  (test-eq default-style-points (task-style-points walk-task))
  (let ((s (task-settings thesis-walk-task)))
    (test-equal "appendix F's infinite friction" #f (assq-ref s 'friction))
    (test-equal 10.0 (assq-ref s 'motor-gain))
    (test-equal 20.0 (assq-ref s 'motor-fmax)))
  (test-equal (operator-set-names thesis-operators) (operator-set-names (task-operators thesis-walk-task)))
  (test-equal "the creature's inputs are all readable" (operator-set-inputs thesis-operators)
    (operator-set-inputs (task-operators thesis-walk-task)))
  (test-equal "the thesis's terminals: positions and angles, time withheld (4.0.4.1)"
    (delete "time" (%operator-set-inputs thesis-operators))
    (%operator-set-terminals (task-operators thesis-walk-task)))
  (test-equal "appendix C's drop start" 2.0 (assq-ref (task-settings thesis-walk-task) 'start-height))
  (test-equal "walk-task starts resting" #f (assq-ref (task-settings walk-task) 'start-height))
  (test-eq thesis-style-points (task-style-points thesis-walk-task))
  (test-eq 'beam (assq-ref (task-settings thesis-balance-task) 'scene))
  (test-equal "a thin beam, narrower than the 1.2 m body" 0.6 (assq-ref (task-settings thesis-balance-task) 'beam-width))
  (test-equal 2.0 (assq-ref (task-settings thesis-balance-task) 'start-height))
  (test-equal (%operator-set-terminals (task-operators thesis-walk-task))
    (%operator-set-terminals (task-operators thesis-balance-task)))
  (test-eq thesis-walk-task (find-task 'thesis-walk-task))
  (let ((t (task-with walk-task #:friction 0.5 #:motor-gain 5 #:motor-fmax 7)))
    (test-equal 0.5 (assq-ref (task-settings t) 'friction))
    (test-equal 5.0 (assq-ref (task-settings t) 'motor-gain))
    (test-equal 7.0 (assq-ref (task-settings t) 'motor-fmax)))
  (test-equal "friction #f is infinite" #f (assq-ref (task-settings (task-with walk-task #:friction #f)) 'friction))
  (test-equal "a negative fmax is refused" 'evomotion-usage-error
    (car (condition-of (lambda () (task-with walk-task #:motor-fmax -1)))))
  (test-equal "a negative friction is refused, not read as infinite" 'evomotion-usage-error
    (car (condition-of (lambda () (task-with walk-task #:friction -1)))))
  (test-equal "zero friction is allowed" 0.0 (assq-ref (task-settings (task-with walk-task #:friction 0)) 'friction))
  (test-equal "a non-number friction is refused" 'evomotion-usage-error
    (car (condition-of (lambda () (task-with walk-task #:friction 'sticky)))))
  ;; The friction model: Coulomb by default (every task's), ODE's force limit on request.
  (test-equal "walk-task's friction is Coulomb's" 'coulomb (assq-ref (task-settings walk-task) 'friction-model))
  (test-equal "and so is make-task's" 'coulomb (assq-ref (task-settings (make-task)) 'friction-model))
  (test-equal "and balance-task's" 'coulomb (assq-ref (task-settings balance-task) 'friction-model))
  (test-equal "and stand-task's" 'coulomb (assq-ref (task-settings stand-task) 'friction-model))
  (test-equal "make-task #:friction-model 'force-limit" 'force-limit
    (assq-ref (task-settings (make-task #:friction-model 'force-limit)) 'friction-model))
  (test-equal "the thesis presets keep appendix F's infinite friction" '(#f #f)
    (map (lambda (t) (assq-ref (task-settings t) 'friction)) (list thesis-walk-task thesis-balance-task)))
  (let ((force-limit (task-with walk-task #:friction-model 'force-limit)))
    (test-equal 'force-limit (assq-ref (task-settings force-limit) 'friction-model))
    (test-assert "and the model changes the motion"
      (let ((c (make-controller (map (lambda (d) (cons d (string->genome "(* 0.7 (sin (* 8 time)))")))
                                     (task-dofs walk-task)))))
        (not (= (run-trajectory-hash (simulate c (task-with force-limit #:max-steps 300)))
                (run-trajectory-hash (simulate c (task-with walk-task #:max-steps 300))))))))
  (let ((c (condition-of (lambda () (task-with walk-task #:friction-model 'sticky)))))
    (test-equal "an unknown friction model is refused" 'evomotion-usage-error (car c))
    (test-assert "naming the choices" (string-contains (format #f "~a" c) "force-limit or coulomb")))
  ;; The same constant controller on the same task: friction and motors change the motion.
  (let* ((c (make-controller (map (lambda (d) (cons d (string->genome "(* 0.7 (sin (* 8 time)))")))
                                  (creature-dofs (sims-creature)))))
         (short (task-with walk-task #:max-steps 300 #:constraints 'none)))
    (test-assert "friction changes the run"
      (not (equal? (run-final-position (simulate c short))
                   (run-final-position (simulate c (task-with short #:friction #f))))))
    (test-assert "the motors change the run"
      (not (equal? (run-final-position (simulate c short))
                   (run-final-position (simulate c (task-with short #:motor-fmax 5))))))))

(test-group "the thesis's terminals and drop start"
  (let ((still (make-controller (map (lambda (d) (cons d (string->genome "0" (task-operators thesis-walk-task))))
                                     (task-dofs thesis-walk-task)))))
    (let ((drop (simulate still (task-with thesis-walk-task #:max-steps 300)))
          (rest (simulate still (task-with thesis-walk-task #:max-steps 300 #:start-height #f))))
      (test-equal "the root starts at y = 2" 2.0 (vector-ref (run-start-position drop) 1))
      (test-assert "and falls onto the plane" (< (vector-ref (run-final-position drop) 1) 1.01))
      (test-equal "resting: the root starts at y = 1" 1.0 (vector-ref (run-start-position rest) 1))
      (test-equal "positions stay relative to the floor" #(0.0 0.0 0.0) (run-scene-offset drop))))
  (let ((beam (simulate (make-controller (map (lambda (d) (cons d (string->genome "0" (task-operators thesis-balance-task))))
                                               (task-dofs thesis-balance-task)))
                        (task-with thesis-balance-task #:max-steps 50))))
    (test-equal "on the beam, 2 m above its top" 3.0 (vector-ref (run-start-position beam) 1)))
  (test-assert "random controllers never draw the withheld time input"
    (not (any (lambda (i) (string-contains (controller->string (random-controller thesis-walk-task #:seed 5 #:index i)) "time"))
              (iota 40))))
  (test-assert "walk-task's do"
    (any (lambda (i) (string-contains (controller->string (random-controller walk-task #:seed 5 #:index i)) "time"))
         (iota 40)))
  (test-assert "a genome read from text may still name a withheld input"
    (genome? (string->genome "(+ time 1)" (task-operators thesis-walk-task))))
  (test-equal "task-with keeps the withheld inputs across a change of operators"
    (%operator-set-terminals (task-operators thesis-walk-task))
    (%operator-set-terminals (task-operators (task-with thesis-walk-task #:operators '(+ - * /)))))
  (test-equal "#:withheld '() gives every input back"
    (%operator-set-inputs (task-operators walk-task))
    (%operator-set-terminals (task-operators (task-with thesis-walk-task #:withheld '()))))
  (test-raises "an unknown withheld input" 'evomotion-usage-error (task-with walk-task #:withheld '(speed)))
  (test-raises "a bad start height" 'evomotion-usage-error (task-with walk-task #:start-height -1)))

(test-group "appendix C's start: Z = 1 and the rotated root; the landing"
  (let* ((still (make-controller (map (lambda (d) (cons d (string->genome "0" (task-operators thesis-walk-task))))
                                      (task-dofs thesis-walk-task))))
         (c-task (task-with thesis-walk-task #:max-steps 300 #:start-z 1 #:start-rotation '(yzx 90 0 90)))
         (s (task-settings c-task))
         (q (assq-ref s 'start-rotation))
         (h (/ (sqrt 2) 2)))
    (test-equal "start-z reads back" 1.0 (assq-ref s 'start-z))
    (test-assert "(yzx 90 0 90) reads back as the quaternion Ry(90) Rx(90), #(1/2 1/2 1/2 -1/2)"
      (every (lambda (got want) (< (abs (- got want)) 1e-12)) (vector->list q) (list 0.5 0.5 0.5 -0.5)))
    (test-equal "and the quaternion form sets the same bits" s (task-settings (task-with c-task #:start-rotation q)))
    (test-equal "the defaults: #f, #f" '(#f #f)
      (map (lambda (k) (assq-ref (task-settings thesis-walk-task) k)) '(start-z start-rotation)))
    (let ((run (simulate still c-task)))
      (test-equal "the root starts at Z = 1, y = 2" '(1.0 2.0)
        (list (vector-ref (run-start-position run) 2) (vector-ref (run-start-position run) 1)))
      (test-assert "turned so its Z axis points down: 5.2's forward check ends the run at its first look"
        (and (memq (run-exit-reason run) '(backwards horizontal)) (<= (run-steps run) 100))))
    (test-assert "a start Z survives a change of scene"
      (equal? 1.0 (assq-ref (task-settings (task-with c-task #:scene 'beam)) 'start-z)))
    (test-raises "a non-unit quaternion" 'evomotion-usage-error (task-with walk-task #:start-rotation #(1 1 0 0)))
    (test-raises "a bad Euler order" 'evomotion-usage-error (task-with walk-task #:start-rotation '(yyx 90 0 90)))
    (test-raises "a bad start Z" 'evomotion-usage-error (task-with walk-task #:start-z 1e6)))
  (let* ((still (make-controller (map (lambda (d) (cons d (string->genome "0" (task-operators thesis-walk-task))))
                                      (task-dofs thesis-walk-task))))
         (drop (simulate still (task-with thesis-walk-task #:max-steps 300))))
    (test-assert "the drop lands once its fall ends" (< 10 (run-landing-step drop) 100))
    (test-assert "its highest point after landing is near the resting height, not the 2 m start"
      (< 0.8 (run-max-y-after-landing drop) 1.2))
    (test-equal "a run made by hand without a landing" '(#f #f)
      (let ((r (make-run-record))) (list (run-landing-step r) (run-max-y-after-landing r))))
    (test-equal "and with one" '(40 2.5)
      (let ((r (make-run-record #:landing-step 40 #:max-y-after-landing 2.5)))
        (list (run-landing-step r) (run-max-y-after-landing r))))))

(test-group "scoring by the distance to a target (5.4)"
  (let* ((still (make-controller (map (lambda (d) (cons d (string->genome "0" (task-operators thesis-walk-task))))
                                      (task-dofs thesis-walk-task))))
         (t (task-with thesis-walk-task #:max-steps 300 #:target #(0 1 20) #:score-by 'target))
         (run (simulate still t)))
    (test-equal 'target (assq-ref (task-settings t) 'score-by))
    (test-equal "final-z by default" 'final-z (assq-ref (task-settings thesis-walk-task) 'score-by))
    (test-equal "the record knows" 'target (run-score-by run))
    (test-equal "4 at the target, 0 at 20 m" (map-range (run-final-target-distance run) 0 20 4 0)
      (thesis-base-fitness run 1.0))
    (test-assert "near 0 for a figure that stays 20 m away" (< (abs (thesis-base-fitness run 1.0)) 0.01))
    (test-equal "by hand" 3.0
      (thesis-base-fitness (make-run-record #:score-by 'target #:final-target-distance 5.0) 1.0))
    (test-equal "final-z by hand" 0.8 (thesis-base-fitness (make-run-record #:final-position #(0 1 4)) 1.0))
    (test-raises "without a target it is refused" 'evomotion-usage-error (task-with walk-task #:score-by 'target))
    (test-raises "an unknown score" 'evomotion-usage-error (task-with walk-task #:score-by 'distance))))

;;; One table per definition struct: task settings and breeding options come from C++.

(define (message-of thunk)
  "The formatted message of the evomotion condition THUNK raises, or #f."
  (let ((c (condition-of thunk)))
    (and c (pair? (cdr c)) (= (length (cdr c)) 4) (string? (caddr c))
         (apply format #f (caddr c) (or (cadddr c) '())))))

(test-group "task settings: one table"
  (let ((names (task-setting-names)))
    (test-assert "every reported setting is a table key, in table order"
      (equal? (map car (task-settings walk-task)) (filter (lambda (k) (not (eq? k 'creature))) names)))
    (test-assert "each has a doc" (every string? (map task-setting-doc names)))
    (test-equal #f (task-setting-doc 'no-such-setting))
    (let ((c (condition-of (lambda () (task-with walk-task #:settings '((no-such-setting . 1)))))))
      (test-equal "an unknown key is a usage error" 'evomotion-usage-error (car c))
      (test-equal "of the procedure" "task-with" (cadr c))
      (let ((m (message-of (lambda () (task-with walk-task #:settings '((no-such-setting . 1)))))))
        (test-assert "naming the key and listing every known key from the table"
          (and (string-contains m "no-such-setting")
               (every (lambda (k) (string-contains m (symbol->string k))) names))))))
  ;; The docs list every setting of the table (docs/scheme.md, "Task settings").
  (let* ((docs (call-with-input-file (string-append (dirname (dirname (data-file "x"))) "/../docs/scheme.md")
                 get-string-all))
         (from (string-contains docs "#### Task settings"))
         (to (and from (string-contains docs "#### Scenes" from)))
         (section (and to (substring docs from to))))
    (test-assert "docs/scheme.md has the Task settings section" section)
    (for-each (lambda (k)
                (test-assert (format #f "docs/scheme.md lists the task setting ~a" k)
                  (and section (string-contains section (format #f "`~a`" k)))))
              (task-setting-names)))
  ;; Any setting of the table is a keyword of make-task and task-with.
  (test-equal 0.5 (assq-ref (task-settings (task-with balance-task #:beam-height 0.5)) 'beam-height))
  (test-equal 4 (assq-ref (task-settings (make-task #:nonfoot-contacts 4)) 'nonfoot-contacts))
  (test-equal 10.0 (assq-ref (task-settings (task-with walk-task #:episode-seconds 10.0)) 'episode-seconds))
  (let ((c (condition-of (lambda () (task-with walk-task #:no-such-keyword 1)))))
    (test-equal "an unknown keyword" 'evomotion-usage-error (car c))
    (test-equal "task-with" (cadr c)))
  (test-equal "a bad value names the setting" 'evomotion-usage-error
    (car (condition-of (lambda () (task-with walk-task #:max-steps 0))))))

(test-group "breeding options: one table, defaults from C++"
  (test-equal '(tournament crossover mutation limit max-size oversize elitism selection init-min init-max
                mutation-scope buffer-of crossover-dofs crossover-point islands migrants migration-every topology
                mirror steady-state in-flight arrival)
    (breed-option-names))
  (test-equal '(10 0.9 0.1 size 200 mixed 1 tournament 2 6 genome limit all koza 1 5 5 ring #f #f 0 any)
    (map breed-option-default (breed-option-names)))
  (test-assert (string? (breed-option-doc 'buffer)))
  (test-equal "evolution-options: defaults, then what is given, in table order"
    '((tournament . 3) (crossover . 0.9) (mutation . 0.1) (limit . depth) (max-size . 200) (oversize . mixed)
      (elitism . 1) (selection . tournament) (init-min . 2) (init-max . 6) (mutation-scope . genome)
      (buffer-of . limit) (crossover-dofs . all) (crossover-point . koza) (islands . 1) (migrants . 5)
      (migration-every . 5) (topology . ring) (mirror . #f) (steady-state . #f) (in-flight . 0) (arrival . any))
    (evolution-options #:limit 'depth #:tournament 3 #:pop 7))
  (test-equal "an unknown option names the procedure" "breed-option-default"
    (cadr (condition-of (lambda () (breed-option-default 'no-such-option))))))

;;; Scenes made of boxes, with endings, need no C++.

(define still-controller
  (make-controller (map (lambda (d) (cons d (string->genome "0"))) (creature-dofs sims))))

(test-group "scenes: the beam is a scene value"
  (test-equal 'beam (task-scene balance-task))
  (test-equal 'ground (task-scene walk-task))
  ;; A described copy of the beam scene runs the same as the built-in one.
  (let* ((beam (make-scene 'my-beam #:floor 1.0
                           #:boxes (list (scene-box 'beam #(2.0 1.0 12.0) #(0.0 0.5 4.0)))
                           #:endings (list (touch-ending 'ground 'ground-contact)
                                           (pass-ending #(0.0 0.0 10.0) #(0.0 0.0 1.0) 'crossed))))
         (short-beam (task-with balance-task #:max-steps 300))
         (mine (task-with short-beam #:scene beam)))
    (test-equal "the description reads back" beam (task-scene mine))
    (test-equal "and runs bit for bit as the built-in beam"
      (run-trajectory-hash (simulate still-controller short-beam))
      (run-trajectory-hash (simulate still-controller mine)))
    (test-equal "task-settings round-trip through #:settings (checkpoints, .gp metadata)"
      (task-settings mine) (task-settings (task-with walk-task #:settings (task-settings mine))))))

(test-group "scenes: steps, a gap and a slope"
  (let* ((steps (steps-scene #:count 3 #:rise 0.2 #:start 1.0))
         (task (make-task #:scene steps #:max-steps 200 #:constraints '(max-height))))
    (test-equal "three boxes tagged step" 3
      (length (filter (lambda (c) (and (eq? (car c) 'box) (eq? (cadr c) 'step))) (cdr (task-scene task)))))
    (test-equal "standing still before the steps runs to the end" 'completed
      (run-exit-reason (simulate still-controller task))))
  ;; A gap: two platforms, the creature placed over the gap falls to the plane.
  (let* ((gap (lambda (x) (make-scene 'gap #:floor 0.5
                                      #:boxes (list (scene-box 'platform #(6.0 0.5 4.0) #(0.0 0.25 0.0))
                                                    (scene-box 'platform #(6.0 0.5 4.0) (vector 0.0 0.25 (+ 4.0 x))))
                                      #:endings (list (touch-ending 'ground 'ground-contact)))))
         (on (make-task #:scene (gap 1.0) #:max-steps 200 #:constraints '(ground-contact)))
         (r (simulate still-controller on)))
    (test-equal "on the platform nothing ends the run" 'completed (run-exit-reason r))
    (test-equal "no contact with the plane" 0 (apply + (run-ground-contacts r))))
  (let* ((gap (make-scene 'hole #:floor 0.5
                          #:boxes (list (scene-box 'platform #(6.0 0.5 4.0) #(0.0 0.25 -3.0))
                                        (scene-box 'platform #(6.0 0.5 4.0) #(0.0 0.25 3.0)))
                          #:endings (list (touch-ending 'ground 'ground-contact))))
         (task (make-task #:scene gap #:max-steps 300 #:constraints '(ground-contact)))
         (r (simulate still-controller task)))
    (test-equal "over the gap it falls to the plane: ground-contact" 'ground-contact (run-exit-reason r))
    (test-equal "ground-contact #f switches the touch ending off" 'completed
      (run-exit-reason (simulate still-controller (task-with task #:ground-contact #f)))))
  ;; A slope: one turned box.
  (let* ((slope (make-scene 'slope #:floor 1.0
                            #:boxes (list (scene-box 'ramp #(6.0 0.2 10.0) #(0.0 0.9 0.0)
                                                     #:orientation #(0.9990482 -0.0436194 0.0 0.0)))
                            #:endings (list (touch-ending 'ground 'ground-contact))))
         (task (make-task #:scene slope #:max-steps 100 #:constraints '(ground-contact) #:friction #f)))
    (test-equal "a turned box holds the creature up" 'completed (run-exit-reason (simulate still-controller task)))
    (test-assert "its orientation reads back"
      (= 5 (length (car (filter (lambda (c) (eq? (car c) 'box)) (cdr (task-scene task))))))))
  ;; Bad descriptions are usage errors of the procedure, naming what is wrong.
  (test-equal "make-scene refuses a built-in name" 'evomotion-usage-error
    (car (condition-of (lambda () (make-scene 'beam)))))
  (let ((m (message-of (lambda () (make-task #:scene (make-scene 'bad #:endings (list (touch-ending 'lava 'fallen))))))))
    (test-assert "an ending of a tag no box carries" (and m (string-contains m "lava"))))
  (let ((m (message-of (lambda ()
                          (make-task #:scene (make-scene 'bad #:endings (list (touch-ending 'ground 'no-such-exit))))))))
    (test-assert "an unknown exit name" (and m (string-contains m "exit reason")))))

(test-group "standing and tracking: balance sensors, pushes, track-task (issue 12)"
  (let* ((toe (bvh->creature (data-file "toe-rig.bvh") #:limits (data-file "toe-rig.limits")))
         (stand (task-with stand-task #:creature toe #:max-steps 300))
         (inputs (operator-set-inputs (task-operators stand))))
    (test-equal "walk-task keeps the thesis's 22 terminals" 22 (length (operator-set-inputs (task-operators walk-task))))
    (test-equal "stand-task offers the balance sensors" #t (assq-ref (task-settings stand-task) 'balance-sensors))
    (test-equal '(40.0 2.0 0.2) (assq-ref (task-settings stand-task) 'pushes))
    (test-eq "stand-task's friction is Coulomb" 'coulomb (assq-ref (task-settings stand-task) 'friction-model))
    (test-eq "the figure keeps stand-task's friction" 'coulomb (assq-ref (task-settings stand) 'friction-model))
    (test-assert "the balance sensors carry over to the new figure" (member '(contact l_foot) inputs))
    (test-assert (member '(com-vel z) inputs))
    (test-assert (member '(pitch torso) inputs))
    (test-equal "the figure keeps its name (the sensors are a task setting)" 'toe-rig (task-creature-name stand))
    (test-equal "the registry holds the figure alone" (creature-inputs (task-creature (task-with walk-task #:creature (task-creature stand) #:balance-sensors #f)))
      (creature-inputs 'toe-rig))
    (test-equal "an old-style name, toe-rig+balance, still gives the inputs" inputs (creature-inputs 'toe-rig+balance))
    (let* ((still (make-controller (map (lambda (d) (cons d (string->genome "0" (task-operators stand))))
                                        (task-dofs stand))))
           (pushed (simulate still stand))
           (calm (simulate still (task-with stand #:settings '((pushes . #f))))))
      (test-assert "the pushes move the figure" (not (= (run-trajectory-hash pushed) (run-trajectory-hash calm))))
      (test-equal "the same seed, the same run" (run-trajectory-hash pushed) (run-trajectory-hash (simulate still stand)))
      (test-assert "another seed, another run"
        (not (= (run-trajectory-hash pushed)
                (run-trajectory-hash (simulate still (task-with stand #:settings '((push-seed . 7))))))))
      (test-assert "stand-fitness counts the time stood" (> (stand-fitness calm 1) 3.9)))
    (test-equal "pushes: a duration as long as the interval" 'evomotion-usage-error
      (car (condition-of (lambda () (task-with stand #:settings '((pushes 10 1 1))))))))
  (let* ((clip (data-file "toe-rig.bvh"))
         (track (track-task clip #:limits (data-file "toe-rig.limits") #:seconds 0.5))
         (ops (task-operators track))
         (inputs (operator-set-inputs ops)))
    (test-equal 56 (task-max-steps track))
    (test-eq "track-task's friction is Coulomb" 'coulomb (assq-ref (task-settings track) 'friction-model))
    (test-eq "#:settings can set it back" 'force-limit
      (assq-ref (task-settings (track-task clip #:limits (data-file "toe-rig.limits") #:seconds 0.5
                                           #:settings '((friction-model . force-limit))))
                'friction-model))
    (test-assert "the clip's phase is an input" (memq 'phase inputs))
    (test-assert "so are its angles" (member '(ref x l_shin) inputs))
    (test-approximate 0.08 (creature-clip-seconds (task-creature track)) 1e-12)
    (let* ((play (make-controller
                  (map (lambda (d)
                         (let ((in (find (lambda (i) (and (pair? i) (eq? (car i) 'ref)
                                                          (eq? d (string->symbol (format #f "~a-~a" (caddr i) (cadr i))))))
                                         inputs)))
                           (cons d (string->genome (input->string in) ops))))
                       (task-dofs track))))
           (run (simulate play track)))
      (test-equal "the open-loop player stands through the (still) clip" 56 (run-steps run))
      (test-assert "its pose error is small" (< (run-pose-error run) 0.05))
      (test-assert "track-fitness rewards it" (> (track-fitness run 1) 3.0))
      (test-assert "its root stays where the clip's does" (< (track-root-error run) 0.05))
      (test-approximate "track-fitness is the documented sum"
        (* (/ (run-steps run) (run-max-steps run))
           (+ (* 2 (exp (- (/ (run-pose-error run) 0.5))))
              (* 2 (max 0 (- 1 (/ (run-root-error run) (* 0.5 (run-body-height run))))))))
        (track-fitness run 1) 1e-12)
      (test-assert "its root follows the clip's along the way" (< (run-root-error run) 0.05))
      (test-assert "the root error is not the pose error" (not (= (run-root-error run) (run-pose-error run)))))
    (test-assert "the clip's root pitch, roll and position are inputs"
      (every (lambda (i) (member i inputs)) '((ref pitch torso) (ref roll torso) (ref pos y torso))))
    (test-equal "a standing clip grounds nothing" '() (creature-clip-grounded (task-creature track)))
    (test-equal "nor leaves the stops" '() (creature-clip-outside-stops (task-creature track)))
    (test-approximate "off-clip: 0.15 of the standing height by default"
      (* 0.15 (creature-height (task-creature track))) (assq-ref (task-settings track) 'off-clip) 1e-12)
    (test-equal "#:off-clip #f turns it off" #f
      (assq-ref (task-settings (track-task clip #:limits (data-file "toe-rig.limits") #:off-clip #f)) 'off-clip))
    (let ((c (condition-of (lambda () (track-task clip #:limits (data-file "toe-rig.limits") #:off-clip -1)))))
      (test-equal "a bad #:off-clip" 'evomotion-usage-error (car c))
      (test-assert "is track-task's error" (string-contains (format #f "~a" c) "track-task")))
    (let ((c (condition-of (lambda () (task-with walk-task #:settings '((off-clip . 0.5)))))))
      (test-equal "off-clip without a clip" 'evomotion-usage-error (car c))
      (test-assert "says it needs a reference clip" (string-contains (format #f "~a" c) "reference clip")))
    (test-assert "off-clip is an exit reason" (memq 'off-clip exit-reasons))
    (test-equal "nor does it lower the horizontal threshold" 0.3 (assq-ref (task-settings track) 'horizontal))
    (let ((c (condition-of (lambda () (track-task clip #:limits (data-file "toe-rig.limits") #:start 'upright)))))
      (test-equal "#:start must be clip or rest" 'evomotion-usage-error (car c))
      (test-assert "names track-task" (string-contains (format #f "~a" c) "track-task")))
    (let ((c (condition-of (lambda () (track-task (data-file "thesis-sims.bvh")
                                                  #:creature (bvh->creature clip #:limits (data-file "toe-rig.limits")))))))
      (test-equal "a clip of another skeleton" 'evomotion-usage-error (car c))
      (test-assert "names the joints" (string-contains (format #f "~a" c) "L_Shin")))))

(test-group "track-task starts in the clip's first frame (the shared mocap walk)"
  (let* ((clip (evomotion-data-file "mocap/mocapbank-walk.bvh"))
         (limits (evomotion-data-file "mocap/mocapbank-walk.limits"))
         (hold (lambda (task)
                 (make-controller (map (lambda (d) (cons d (string->genome "0" (task-operators task))))
                                       (task-dofs task))
                                  #:creature (task-creature-name task))))
         (error-after-one-step
          (lambda (start)
            (let ((task (track-task clip #:limits limits #:seconds 0.009 #:start start)))
              (run-pose-error (simulate (hold task) task))))))
    ;; The rest pose is 0.49 rad (mean per DOF) from the clip's first frame; the start pose is
    ;; that frame within the stop margins.
    (test-assert "#:start 'clip begins on the clip" (< (error-after-one-step 'clip) 0.02))
    (test-assert "#:start 'rest begins in the rest pose" (> (error-after-one-step 'rest) 0.4))
    ;; The clip kneels on its right knee from about 4.3 s to 11.7 s, bent forward (the hips'
    ;; up axis down to 0.37 of vertical): neither is a fall of the figure that follows it.
    (let ((task (track-task clip #:limits limits #:seconds 1)))
      (test-equal "the kneel's thigh and shin are grounded" '(righthip rightknee)
        (creature-clip-grounded (task-creature task)))
      ;; The walking limits clip the kneel: the left hip flexes to -143 degrees against a stop at
      ;; -90, in about half the frames; the limits made for tracking hold the whole clip.
      (let ((hip (assq 'lefthip-x (creature-clip-outside-stops (task-creature task)))))
        (test-assert "the walking limits: the left hip leaves its stop in about half the frames"
          (and hip (< 0.4 (list-ref hip 1) 0.6) (< (list-ref hip 2) -2.4)
               (< (abs (- (list-ref hip 4) (* -90 (/ 3.141592653589793 180)))) 1e-9))))
      (test-equal "the tracking limits hold the whole clip" '()
        (creature-clip-outside-stops
         (task-creature (track-task clip #:limits (evomotion-data-file "mocap/mocapbank-walk-track.limits") #:seconds 1))))
      (test-assert "horizontal: below half the clip's lowest up axis"
        (let ((h (assq-ref (task-settings task) 'horizontal)))
          (and (< 0.15 h 0.2) (< h 0.3)))))))

;; DeepMimic's walk as a reference clip (issue 32): the humanoid takes its angles, the clip's
;; root loops forward, an open-loop player starts on the clip, both exports write the clip.
(test-group "track-task follows a DeepMimic motion file"
  (let* ((walk (evomotion-data-file "deepmimic/humanoid3d_walk.txt"))
         (task (track-task walk #:seconds 0.09))
         (figure (task-creature task))
         (ops (task-operators task))
         (inputs (operator-set-inputs ops)))
    (test-equal "the default figure is DeepMimic's humanoid, named for the clip"
      'humanoid3d+humanoid3d_walk (task-creature-name task))
    (test-approximate "the clip lasts its 38 intervals" (* 38 0.033332) (creature-clip-seconds figure) 1e-9)
    (test-assert "its angles are inputs" (member '(ref x right_knee) inputs))
    (test-equal "the walk puts nothing but the feet on the floor" '() (creature-clip-grounded figure))
    (let* ((play (make-controller
                  (map (lambda (d)
                         (let* ((s (symbol->string d))
                                (cut (string-rindex s #\-)))
                           (cons d (string->genome (format #f "(ref ~a ~a)" (substring s (+ cut 1)) (substring s 0 cut)) ops))))
                       (task-dofs task))
                  #:creature (task-creature-name task)))
           (run (simulate play task)))
      (test-equal "the open-loop player lasts the 0.09 s" 10 (run-steps run))
      ;; Residual control: the all-zero controller is that player, the reference outside the genomes.
      (let* ((residual (track-task walk #:seconds 0.09 #:residual #t))
             (zero (make-controller (map (lambda (d) (cons d (string->genome "0" ops))) (task-dofs task))
                                    #:creature (task-creature-name task))))
        (test-eq "#:residual #t sets the control mode" 'residual (assq-ref (task-settings residual) 'control))
        (test-equal "the zero correction plays the clip" (run-trajectory-hash run)
          (run-trajectory-hash (simulate zero residual)))
        ;; A start elsewhere in the clip, with its velocities: another run, the same each time.
        (let ((later (task-with residual #:clip-start 0.5 #:clip-velocities #t)))
          (test-approximate 0.5 (assq-ref (task-settings later) 'clip-start) 1e-12)
          (test-assert "starts elsewhere" (not (= (run-trajectory-hash (simulate zero later))
                                                   (run-trajectory-hash (simulate zero residual)))))
          (test-equal "deterministically" (run-trajectory-hash (simulate zero later))
            (run-trajectory-hash (simulate zero later)))))
      (test-equal "residual control needs a clip" 'evomotion-usage-error
        (car (condition-of (lambda () (task-with walk-task #:control 'residual)))))
      (test-equal "so does a start in the clip" 'evomotion-usage-error
        (car (condition-of (lambda () (task-with walk-task #:clip-start 1.0)))))
      (test-assert "starting on the clip, it stays near it" (< (run-pose-error run) 0.05))
      (let ((bvh (temp-file "walk-clip.bvh"))
            (glb (temp-file "walk-clip.glb")))
        (let ((clip-run (export-bvh 'clip task bvh #:stride 1)))
          (test-equal "export-bvh 'clip writes the task's steps" 10 (run-steps clip-run))
          (test-assert "the file is BVH" (string-prefix? "HIERARCHY" (call-with-input-file bvh get-string-all))))
        (export-gltf 'clip task glb)
        (test-assert "export-gltf 'clip writes a GLB" (string=? "glTF" (call-with-input-file glb (lambda (p) (get-string-n p 4))))))))
  (let ((c (condition-of (lambda () (track-task (data-file "deepmimic-bad-width.txt"))))))
    (test-equal "a frame of the wrong width" 'evomotion-parse-error (car c))
    (test-assert "names the width it needs" (string-contains (format #f "~a" c) "needs 44")))
  (let ((c (condition-of (lambda () (track-task (evomotion-data-file "deepmimic/humanoid3d_walk.txt")
                                                #:creature (sims-creature))))))
    (test-equal "a figure that is not DeepMimic's" 'evomotion-usage-error (car c))
    (test-assert "says so" (string-contains (format #f "~a" c) "not a DeepMimic figure"))))

;; The creature form (docs/sim.md, "The creature form"): a figure written and read back is the
;; same creature, text for text, and runs the same run, hash for hash.
(test-group "the creature form"
  (define (same-run? a b)
    ;; A random controller of A's DOFs, simulated on A and on B: the same trajectory.
    (let* ((ta (make-task #:creature a #:max-steps 120))
           (tb (make-task #:creature b #:max-steps 120))
           (c (random-controller ta #:seed 3)))
      (= (run-trajectory-hash (simulate c ta)) (run-trajectory-hash (simulate c tb)))))
  (for-each
   (lambda (entry)
     (let* ((label (car entry))
            (figure (cdr entry))
            (file (temp-file (string-append label ".creature")))
            (_ (write-creature figure file))
            (back (read-creature file)))
       (test-equal (string-append label ": the same name") (creature-name figure) (creature-name back))
       (test-equal (string-append label ": written again, the same text")
         (creature->string figure) (creature->string back))
       (test-equal (string-append label ": the text is the file's")
         (creature->string figure) (call-with-input-file file get-string-all))
       (test-equal (string-append label ": the same DOFs") (creature-dofs figure) (creature-dofs back))
       (test-assert (string-append label ": the same run hash") (same-run? figure back))))
   `(("sims" . ,(sims-creature))
     ("bvh" . ,(bvh->creature (data-file "thesis-sims.bvh") #:limits (data-file "thesis-sims.limits")
                              #:name 'thesis-bvh-form))
     ("deepmimic" . ,(deepmimic-humanoid))))
  (test-assert "a changed creature runs differently (the hash sees the form)"
    ;; The root's density, changed in the text (renamed, so that the registry's sims stays the
    ;; Sims creature).
    (let* ((text (creature->string (sims-creature)))
           (at (string-contains text "(density "))
           (heavier (string->creature
                     (string-append "(creature sims-heavier" (substring text (string-length "(creature sims") at)
                                    "(density 3.0)" (substring text (+ 1 (string-index text #\) at)))))))
      (and (equal? (creature-dofs heavier) (creature-dofs (sims-creature)))
           (not (same-run? (sims-creature) heavier)))))
  (test-assert "read-creature registers the creature by name"
    (let ((file (temp-file "renamed.creature"))
          (text (creature->string (sims-creature))))
      (call-with-output-file file
        (lambda (p) (display (string-append "(creature sims-copy" (substring text (string-length "(creature sims"))) p)))
      (read-creature file)
      (memq 'sims-copy (known-creatures))))
  (let* ((file (temp-file "bad.creature"))
         (_ (call-with-output-file file
              (lambda (p) (display "(creature bad\n  (body root (shape box 1 1 1))\n  (body arm (parent hand) (shape box 1 1 1)))\n" p))))
         (c (condition-of (lambda () (read-creature file)))))
    (test-equal "an unknown parent: a parse error" 'evomotion-parse-error (car c))
    (test-equal "naming the file" file (parse-error-file c))
    (test-equal "the line" 3 (parse-error-line c))
    (test-equal "the column of the name" 21 (parse-error-column c))
    (test-assert "and what was expected" (string-contains (parse-error-what c) "no body named hand")))
  (let ((c (condition-of (lambda () (string->creature "(creature bad\n  (body root (shape cube 1 1 1)))")))))
    (test-equal "an unknown shape, at its name" '(2 21) (list (parse-error-line c) (parse-error-column c)))
    (test-assert "saying what a shape may be" (string-contains (parse-error-what c) "box, capsule or sphere")))
  (let* ((text "(creature bad (body root (shape box 1 1 1) (size 2)))")
         (c (condition-of (lambda () (string->creature text)))))
    (test-equal "an unknown row" 'evomotion-parse-error (car c))
    (test-equal "at the row" (+ 1 (string-contains text "(size")) (parse-error-column c))
    (test-assert "listing the rows" (string-contains (parse-error-what c) "(parent ...)")))
  (let ((c (condition-of (lambda () (string->creature "(creature bad (body root (shape box 1 -1 1)))")))))
    (test-equal "a creature validate refuses: a parse error too" 'evomotion-parse-error (car c))
    (test-assert "with validate's reason" (string-contains (parse-error-what c) "size")))
  (test-equal "write-creature names itself" "write-creature"
    (cadr (condition-of (lambda () (write-creature 'sims "/tmp/x")))))
  (test-equal "a missing file" 'evomotion-error (car (condition-of (lambda () (read-creature "/nonexistent/x.creature"))))))

;; #:starts K (issue 32): each evaluation runs K starts evenly spaced over the clip, each the run
;; a single start at that clip time gives, and scores the mean; the same on any thread count,
;; after a resume, and in a replay of the written best.gp.
(test-group "track-task #:starts"
  (let* ((walk (evomotion-data-file "deepmimic/humanoid3d_walk.txt"))
         (one (track-task walk #:seconds 0.2 #:residual #t #:settings '((clip-velocities . #t))))
         (task (track-task walk #:seconds 0.2 #:residual #t #:starts 3 #:settings '((clip-velocities . #t))))
         (len (creature-clip-seconds (task-creature task)))
         (ops (task-operators task))
         (zero (make-controller (map (lambda (d) (cons d (string->genome "0" ops))) (task-dofs task))
                                #:creature (task-creature-name task)))
         (run (simulate zero task))
         (starts (run-starts run)))
    (test-eqv "the setting" 3 (assq-ref (task-settings task) 'starts))
    (test-equal "one start has no start records" '() (run-starts (simulate zero one)))
    (test-eqv "three start records" 3 (length starts))
    (test-equal "the record is its first start's"
      (list (run-trajectory-hash (car starts)) (run-steps (car starts)) (run-pose-error (car starts)))
      (list (run-trajectory-hash run) (run-steps run) (run-pose-error run)))
    (test-equal "start k is the run from clip-start k/3 of the clip"
      (map (lambda (k) (run-trajectory-hash (simulate zero (task-with one #:clip-start (/ (* len k) 3))))) '(0 1 2))
      (map run-trajectory-hash starts))
    (let ((mean (/ (apply + (map (lambda (r) (track-fitness r 1.0)) starts)) 3))
          (e (evaluate zero task #:phase 1.0)))
      (test-assert "the starts differ" (not (apply = (map (lambda (r) (track-fitness r 1.0)) starts))))
      (test-approximate "fitness is the mean over the starts (no style points at work)"
        mean (- (assq-ref e 'fitness) (* 1.0 (apply + (map cdr (assq-ref e 'terms))))) 1e-12))
    (let* ((quiet (lambda (thunk) (let ((v #f)) (with-output-to-string (lambda () (set! v (thunk)))) v)))
           (go (lambda* (threads #:key (checkpoint #f) (stop #f) (out #f))
                 (quiet (lambda () (evolve task #:pop 6 #:generations 3 #:seed 5 #:threads threads #:seeds (list zero)
                                           #:checkpoint checkpoint #:out out
                                           #:on-generation (and stop (lambda (e) (and (= (assq-ref e 'generation) 1) 'stop))))))))
           (dir (temp-file "starts-out"))
           (a (go 1 #:out dir))
           (b (go 2))
           (cp (temp-file "starts-checkpoints")))
      (go 2 #:checkpoint cp #:stop #t)
      (let ((resumed (quiet (lambda () (resume cp #:task task #:threads 1)))))
        (test-equal "the same on 1 and 2 threads" (result-history a) (result-history b))
        (test-equal "and after a resume" (result-history a) (result-history resumed))
        (test-equal "the same best" (controller->string (result-best a)) (controller->string (result-best resumed))))
      (test-eq "a replay of best.gp gives its recorded fitness" #t
        (assq-ref (evaluate (string-append dir "/best.gp") task) 'recorded-matches))))
  (for-each
   (lambda (k)
     (let ((c (condition-of (lambda () (track-task "/nonexistent/clip.txt" #:starts k)))))
       (test-equal (format #f "#:starts ~s is refused before the clip is read" k)
         '(evomotion-usage-error "track-task") (list (car c) (cadr c)))))
   '(0 -2 1.5 2.0 x))
  (for-each
   (lambda (k)
     (let ((c (condition-of (lambda () (task-with walk-task #:starts k)))))
       (test-equal (format #f "task-with #:starts ~s" k) '(evomotion-usage-error "task-with") (list (car c) (cadr c)))))
   '(0 -1 1.5 1001 2)))

;; (ref-vel AXIS JOINT) inputs (issue 32): opt-in, the clip's joint velocities.
(test-group "track-task #:ref-vel"
  (let* ((walk (evomotion-data-file "deepmimic/humanoid3d_walk.txt"))
         (plain (track-task walk #:seconds 0.1))
         (task (track-task walk #:seconds 0.1 #:ref-vel #t #:residual #t))
         (inputs (operator-set-inputs (task-operators task))))
    (test-assert "off by default" (not (member '(ref-vel x right_knee) (operator-set-inputs (task-operators plain)))))
    (test-assert "one per DOF with #:ref-vel #t" (member '(ref-vel x right_knee) inputs))
    (test-eqv (+ (length (operator-set-inputs (task-operators plain))) (length (task-dofs task))) (length inputs))
    (test-eq "the setting" #t (assq-ref (task-settings task) 'ref-velocities))
    (test-equal "the creature keeps its name" 'humanoid3d+humanoid3d_walk (task-creature-name task))
    (let* ((c (make-controller (map (lambda (d) (cons d (string->genome "(* 0.01 (ref-vel x right_knee))" (task-operators task))))
                                    (task-dofs task))
                               #:creature (task-creature-name task)))
           (file (temp-file "refvel.gp")))
      (test-eqv "a controller reading them runs" 11 (run-steps (simulate c task)))
      (write-controller c file)
      (test-assert "its file names the sensor groups it reads"
        (string-contains (controller->string c) "(creature humanoid3d+humanoid3d_walk)\n  (sensors balance gait ref-vel)\n"))
      (test-equal "and reads back over the named creature" (controller->string c) (controller->string (read-controller file)))
      (let ((old (temp-file "refvel-old.gp")))
        ;; as written before the sensors were task settings
        (call-with-output-file old
          (lambda (port)
            (display (regexp-substitute/global #f "\\(creature humanoid3d\\+humanoid3d_walk\\)\n  \\(sensors balance gait ref-vel\\)"
                                               (controller->string c)
                                               'pre "(creature humanoid3d+humanoid3d_walk+balance+refvel)" 'post)
                     port)))
        (test-assert "an old file naming humanoid3d+humanoid3d_walk+balance+refvel reads as the same controller"
          (controller=? c (read-controller old)))))
    (test-equal "task-with turns it off again" (operator-set-inputs (task-operators plain))
      (operator-set-inputs (task-operators (task-with task #:ref-velocities #f))))
    (let ((off (operator-set-inputs (task-operators (task-with task #:balance-sensors #f)))))
      (test-assert "balance off keeps it" (and (member '(ref-vel x right_knee) off) (not (member '(com-vel z) off)))))
    (test-raises "it needs a clip" 'evomotion-usage-error (task-with walk-task #:ref-velocities #t))
    (test-raises "#:ref-vel must be a boolean" 'evomotion-usage-error (track-task walk #:ref-vel 1))))

;; Generation 0 of a residual task (issue 32): corrections near zero, (* 0.1 (sin TREE)).
(test-group "a residual task's generation 0"
  (let* ((walk (evomotion-data-file "deepmimic/humanoid3d_walk.txt"))
         (quiet (lambda (thunk) (let ((v #f)) (with-output-to-string (lambda () (set! v (thunk)))) v)))
         (gen0 (lambda (task) (result-population (quiet (lambda () (evolve task #:pop 4 #:generations 1 #:seed 2 #:threads 1))))))
         (residual (track-task walk #:seconds 0.05 #:residual #t))
         (pop (gen0 residual))
         (genomes (append-map (lambda (c) (map (lambda (d) (genome->string (controller-genome c d))) (controller-dofs c)))
                              (vector->list pop))))
    (test-assert "every genome is (* 0.1 (sin TREE))" (every (lambda (g) (string-prefix? "(* 0.1 (sin " g)) genomes))
    (test-assert "within the size limit" (every (lambda (c) (every (lambda (d) (<= (genome-size (controller-genome c d)) 200))
                                                                  (controller-dofs c)))
                                                (vector->list pop)))
    (let* ((traced (task-with residual #:trace (map (lambda (d) (format #f "(output ~a)" d)) (task-dofs residual))))
           (r (simulate (vector-ref pop 0) traced)))
      (test-assert "its corrections stay within 0.1 rad"
        (every (lambda (d) (every (lambda (v) (<= (abs v) 0.1)) (vector->list (run-trace r (format #f "(output ~a)" d)))))
               (task-dofs residual))))
    (test-assert "a task under joint control draws trees as before"
      (not (every (lambda (c) (string-prefix? "(* 0.1 (sin " (genome->string (controller-genome c (car (controller-dofs c))))))
                  (vector->list (gen0 (track-task walk #:seconds 0.05))))))
    (test-raises "an operator set without sin is refused" 'evomotion-usage-error
      (gen0 (track-task walk #:seconds 0.05 #:residual #t #:operators '(+ - * /))))))

(test-exit "tasks")
