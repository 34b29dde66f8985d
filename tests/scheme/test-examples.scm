;;; The examples run, at tiny sizes, in the evomotion executable, and write what they promise.
(use-modules (srfi srfi-64) (srfi srfi-1) (ice-9 textual-ports) (evomotion) (harness))

(test-begin "examples")

(define examples-dir (string-append (dirname (dirname (data-file "x"))) "/../examples"))

(define (example name . args)
  "Run examples/NAME with ARGS in the evomotion executable: (STATUS . OUTPUT)."
  (run-command (string-join (append (list (evomotion-binary) (string-append examples-dir "/" name)) args
                                    '("2>&1"))
                            " ")))

(let* ((out (temp-file "walk"))
       (r (example "walk.scm" "--pop" "12" "--generations" "2" "--max-steps" "150" "--threads" "2" "--out" out)))
  (test-equal "walk.scm succeeds" 0 (car r))
  (test-assert "one progress line per generation" (string-contains (cdr r) "gen   1"))
  (for-each (lambda (f) (test-assert (string-append "walk.scm writes " f) (file-exists? (string-append out "/" f))))
            '("best.gp" "best.bvh" "stats.tsv" "checkpoints/checkpoint-000001.scm"))
  (test-assert "the Sims creature takes walk-task's Coulomb friction, which its file records"
    (string-contains (call-with-input-file (string-append out "/best.gp") get-string-all) "(friction-model coulomb)"))
  (test-equal "best.gp reads back as a Sims controller" 'sims
    (controller-creature (read-controller (string-append out "/best.gp"))))
  (test-equal "its checkpoints resume to the same best"
    (controller->string (read-controller (string-append out "/best.gp")))
    (controller->string (result-best (let ((r #f))
                                       (with-output-to-string
                                         (lambda () (set! r (resume (string-append out "/checkpoints")))))
                                       r)))))

;; walk.scm --bvh adds the fallen exit (with the contact clause: the toe rig has feet) unless
;; --fallen off; its value is checked before any work.
(for-each
 (lambda (fallen want)
   (let* ((out (temp-file "walk-bvh"))
          (r (apply example "walk.scm" "--bvh" (data-file "toe-rig.bvh") "--limits" (data-file "toe-rig.limits")
                    "--pop" "6" "--generations" "1" "--max-steps" "60" "--threads" "1" "--out" out
                    (if fallen (list "--fallen" fallen) '()))))
     (test-equal (format #f "walk.scm --bvh --fallen ~a succeeds" fallen) 0 (car r))
     (test-assert (format #f "walk.scm --bvh --fallen ~a: the toe rig's four feet, no gait sensors" fallen)
       (string-contains (cdr r) "has 4 feet (l_foot l_toe r_foot r_toe), the gait sensors need two: balance sensors only"))
     ;; The controller's metadata records the settings that differ from walk-task's.
     (let ((text (call-with-input-file (string-append out "/best.gp") get-string-all)))
       (test-assert (format #f "walk.scm --bvh --fallen ~a: Coulomb friction for a BVH figure" fallen)
         (string-contains text "(friction-model coulomb)"))
       (if want
           (test-assert (format #f "walk.scm --bvh --fallen ~a: the run's fallen setting is ~a" fallen want)
             (string-contains text want))
           (test-assert "walk.scm --bvh --fallen off: walk-task's own (no fallen exit)"
             (and (string-contains text "(task-settings") (not (string-contains text "(fallen"))))))))
 '(#f "0.5" "off")
 '("(fallen (0.4 contact))" "(fallen (0.5 contact))" #f))
;; walk.scm --bvh gives a figure with two feet the balance and the gait sensors (issue 31): the
;; task rebuilt from its best.gp offers them and evolution draws them as terminals.
(let* ((out (temp-file "walk-gait"))
       (r (example "walk.scm" "--bvh" (evomotion-data-file "mocap/mocapbank-walk.bvh")
                   "--limits" (evomotion-data-file "mocap/mocapbank-walk.limits")
                   "--pop" "6" "--generations" "1" "--max-steps" "60" "--threads" "1" "--out" out)))
  (test-equal "walk.scm --bvh (the mocap walk) succeeds" 0 (car r))
  (let* ((task (controller-task (read-controller (string-append out "/best.gp"))))
         (inputs (creature-inputs (task-creature task)))
         (terminals (operator-set-inputs (task-operators task))))
    (for-each (lambda (in)
                (test-assert (format #f "walk.scm --bvh: the task offers and draws ~a" in)
                  (and (member in inputs) (member in terminals))))
              '((contact leftankle) (pitch hips) (com x) (com-vel z) (stance) (state-time) (pitch lefthip)
                (roll lefthip) (yaw hips) (com-stance x) (com-stance z) (com-stance-vel x) (com-stance-vel z)))))
(let ((r (example "walk.scm" "--bvh" (data-file "toe-rig.bvh") "--fallen" "2")))
  (test-equal "walk.scm --fallen 2 is refused" 2 (car r))
  (test-assert "naming the option" (string-contains (cdr r) "--fallen expects a fraction")))

(for-each
 (lambda (name extra)
   (let* ((out (temp-file name))
          (r (apply example name "--bvh" (data-file "toe-rig.bvh") "--limits" (data-file "toe-rig.limits")
                    "--pop" "6" "--generations" "1" "--threads" "1" "--out" out extra)))
     (test-equal (string-append name " succeeds") 0 (car r))
     (test-assert (string-append name " writes its best controller") (file-exists? (string-append out "/best.gp")))
     (test-assert (string-append name " reports a replay hash") (string-contains (cdr r) "replay hash"))
     ;; The metadata always records the friction model (provenance.scm, recorded-always).
     (test-assert (string-append name ": the task's Coulomb friction by default")
       (string-contains (call-with-input-file (string-append out "/best.gp") get-string-all)
                        "(friction-model coulomb)"))
     (when (string=? name "track.scm")
       ;; The balance-feedback seed finds the toe rig's hips (thighs) and feet by name.
       (test-assert "track.scm: balance feedback on the thighs' x and z and the feet's x"
         (string-contains (cdr r) "with balance feedback on 6 DOFs (l_thigh-x l_thigh-z l_foot-x r_thigh-x r_thigh-z r_foot-x)")))))
 '("stand.scm" "track.scm")
 '(("--max-steps" "60") ("--seconds" "0.5")))

(let ((r (example "gallery/track-trace.scm")))
  (test-equal "gallery/track-trace.scm succeeds" 0 (car r))
  (test-assert "and traces the gallery's tracker: its replay hash and its feet on the ground"
    (and (string-contains (cdr r) "1111 steps, completed") (string-contains (cdr r) "replay hash 16566213676410321765")
         (string-contains (cdr r) "steps on the ground: leftankle 1062 rightankle 1106"))))
(let ((r (example "gallery/track-trace.scm" (string-append examples-dir "/gallery/track.gp") "force-limit")))
  (test-equal "gallery/track-trace.scm CONTROLLER force-limit succeeds" 0 (car r))
  (test-assert "and replays on ODE's force limit, where the gallery's tracker loses the clip"
    (string-contains (cdr r) "59 steps, off-clip")))
(let ((r (example "gallery/track-trace.scm" (string-append examples-dir "/gallery/track.gp") "ice")))
  (test-equal "gallery/track-trace.scm with an unknown friction model is refused" 2 (car r))
  (test-assert "naming what it expects" (string-contains (cdr r) "FRICTION-MODEL must be force-limit or coulomb")))

(let ((r (example "walk.scm" "--friction-model" "ice")))
  (test-equal "walk.scm --friction-model ice is refused" 2 (car r))
  (test-assert "naming the option" (string-contains (cdr r) "--friction-model expects force-limit or coulomb")))
(let ((r (example "track.scm" "--bvh" (data-file "toe-rig.bvh") "--friction-model" "ice")))
  (test-equal "track.scm --friction-model ice is refused" 2 (car r))
  (test-assert "naming the option" (string-contains (cdr r) "--friction-model expects force-limit or coulomb")))
(let ((r (example "stand.scm" "--bvh" (data-file "toe-rig.bvh") "--friction-model" "ice")))
  (test-equal "stand.scm --friction-model ice is refused" 2 (car r))
  (test-assert "naming the option" (string-contains (cdr r) "--friction-model expects force-limit or coulomb")))
(let* ((out (temp-file "stand-force-limit"))
       (r (example "stand.scm" "--bvh" (data-file "toe-rig.bvh") "--limits" (data-file "toe-rig.limits")
                   "--friction-model" "force-limit" "--pop" "4" "--generations" "1" "--max-steps" "60"
                   "--threads" "1" "--out" out)))
  (test-equal "stand.scm --friction-model force-limit succeeds" 0 (car r))
  (test-assert "and its controller records the friction model, which is not stand-task's"
    (string-contains (call-with-input-file (string-append out "/best.gp") get-string-all) "(friction-model force-limit)")))

;; gallery/friction.scm: the gallery's walker was evolved under ODE's force-limit friction (1 N
;; per contact and direction) and loses its 20 m under Coulomb friction 1; its humanoids were
;; evolved under Coulomb friction (stand-task's and track-task's) and fall on the force limit.
(let ((r (example "gallery/friction.scm")))
  (test-equal "gallery/friction.scm succeeds" 0 (car r))
  (for-each (lambda (line) (test-assert line (string-contains (cdr r) line)))
            '("walker, force-limit: 2500 of 2500 steps, completed, root travel 20.891 m"
              "walker, coulomb: 300 of 2500 steps, inactive, root travel 0.403 m"
              "stand, force-limit: 905 of 2500 steps, fallen"
              "stand, coulomb: 2500 of 2500 steps, completed, root travel 0.066 m"
              "track, force-limit: 59 of 1111 steps, off-clip"
              "track, coulomb: 1111 of 1111 steps, completed")))

;; walk-clip.scm writes a clip for the figure's own skeleton (the shared mocap file and the toe
;; rig, whose legs have other names): track-task takes it for the same figure, and the clip's
;; root goes forward along +Z as the script's stride and period say (one stride per half
;; period, after the ramp from rest).
(for-each
 (lambda (bvh limits leg)
   (let* ((out (string-append (temp-file "walk-clip") ".bvh"))
          (r (example "walk-clip.scm" "--bvh" bvh "--out" out "--period" "1" "--stride" "0.3" "--seconds" "4")))
     (test-equal (string-append "walk-clip.scm succeeds on " (basename bvh)) 0 (car r))
     (let* ((task (track-task out #:limits limits #:off-clip #f))
            (hold (make-controller (map (lambda (d) (cons d (string->genome "0" (task-operators task))))
                                        (task-dofs task))
                                   #:creature (task-creature-name task)))
            (run (simulate hold task))
            (t (* 0.009 (run-steps run)))
            (speed (/ (* 0.3 leg) 0.5))
            (want (if (< t 1) (* speed (/ (* t t) 2)) (+ (* speed 0.5) (* speed (- t 1)))))
            (start (vector-ref (run-start-position run) 2))
            (moved (- (vector-ref (run-reference-final-position run) 2) start)))
       (test-equal "the clip is for the same figure" (task-dofs (track-task bvh #:limits limits)) (task-dofs task))
       (test-assert (format #f "its root goes ~,3f m forward in ~,2f s (the stride's ~,3f)" moved t want)
         (and (> t 0.5) (< (abs (- moved want)) (* 0.02 want)))))))
 (list (evomotion-data-file "mocap/mocapbank-walk.bvh") (data-file "toe-rig.bvh"))
 (list (evomotion-data-file "mocap/mocapbank-walk.limits") (data-file "toe-rig.limits"))
 '(0.950156 0.9207))
(let ((r (example "walk-clip.scm" "--bvh" (data-file "no-feet.bvh") "--out" (temp-file "no-feet-clip"))))
  (test-equal "walk-clip.scm on a figure without legs fails" 2 (car r))
  (test-assert "naming the joints it looked for" (string-contains (cdr r) "no joint named lefthip")))
(let ((r (example "walk-clip.scm" "--bvh" (data-file "toe-rig.bvh") "--out" (temp-file "x") "--stride" "-1")))
  (test-equal "walk-clip.scm --stride -1 is refused" 2 (car r))
  (test-assert "naming the option" (string-contains (cdr r) "--stride expects a positive number")))

(let ((r (example "quartic.scm" "--runs" "2" "--pop" "300" "--generations" "20" "--out" (temp-file "quartic"))))
  (test-equal "quartic.scm succeeds" 0 (car r))
  (test-assert "and finds the exact solution" (string-contains (cdr r) "exact solution found in 2 of 2 runs")))

(for-each
 (lambda (name)
   (let* ((out (temp-file name))
          (r (example name "--pop" "10" "--generations" "2" "--out" out)))
     (test-equal (string-append name " succeeds") 0 (car r))
     (test-assert (string-append name " writes stats")
       (or (file-exists? (string-append out "/stats.tsv")) (file-exists? (string-append out "/results.tsv"))))
     (when (string=? name "batch.scm")
       ;; The sweep varies something that acts at these sizes: its rows are not all the same.
       (let* ((rows (cdr (string-split (string-trim-right (call-with-input-file (string-append out "/results.tsv")
                                                            get-string-all))
                                       #\newline)))
              (bests (map (lambda (row) (caddr (string-split row #\tab))) rows)))
         (test-equal "batch.scm: one row per tournament size and seed" 9 (length rows))
         (test-assert "batch.scm: the swept setting changes the results"
           (> (length (delete-duplicates bests)) 1))))))
 '("balance.scm" "custom-fitness.scm" "hand-seed.scm" "batch.scm" "steps.scm"))

;; A scene of boxes alone (examples/steps.scm): the run reports its scene's own endings.
(let* ((out (temp-file "steps"))
       (r (example "steps.scm" "--pop" "6" "--generations" "1" "--max-steps" "120" "--out" out)))
  (test-equal "steps.scm succeeds" 0 (car r))
  (test-assert "and reports the best run" (string-contains (cdr r) "m up in"))
  (test-assert "run.scm records the described scene"
    (string-contains (call-with-input-file (string-append out "/run.scm") get-string-all) "steps-and-gap")))

;; The MAP-Elites experiment scripts of docs/experiments.md ("Issue 33"), at a tiny size:
;; archive.scm writes its summary, --resume continues from the run's checkpoints (here a
;; finished run: the same archive.scm) and records the run's own seed and tournament, not the
;; options' defaults; summaries.scm tabulates both kinds of run; population-archive.scm puts an
;; evolve run's last population into an archive over the same cells.
(let* ((out (temp-file "archive"))
       (r (example "experiments/archive.scm" "--task" "walk" "--seed" "3" "--tournament" "2" "--evaluations" "200"
                   "--threads" "2" "--out" out))
       (archive-text (lambda () (call-with-input-file (string-append out "/archive.scm") get-string-all)))
       (summary (lambda () (call-with-input-file (string-append out "/summary.scm") read))))
  (test-equal "experiments/archive.scm succeeds" 0 (car r))
  (test-equal "its summary counts the evaluations" 200 (assq-ref (summary) 'evaluations))
  (let ((before (archive-text))
        (resumed (example "experiments/archive.scm" "--resume" "--threads" "1" "--out" out)))
    (test-equal "archive.scm --resume succeeds" 0 (car resumed))
    (test-equal "and ends with the same archive" before (archive-text))
    (test-equal "its summary has the run's seed" 3 (assq-ref (summary) 'seed))
    (test-equal "and the run's tournament" 2 (assq-ref (summary) 'tournament))
    (test-eq "and says it was resumed" #t (assq-ref (summary) 'resumed)))
  (let* ((ga (temp-file "run"))
         (g (example "experiments/run.scm" "--task" "walk" "--seed" "1" "--pop" "8" "--generations" "2"
                     "--threads" "2" "--out" ga))
         (pa (temp-file "population-archive"))
         (p (example "experiments/population-archive.scm" "--run" ga "--out" pa "--threads" "2"))
         (t (example "experiments/summaries.scm" ga out)))
    (test-equal "experiments/run.scm succeeds" 0 (car g))
    (test-equal "experiments/population-archive.scm succeeds" 0 (car p))
    (test-equal "and offers the last population of 8" 8
      (assq-ref (call-with-input-file (string-append pa "/summary.scm") read) 'population))
    (test-equal "experiments/summaries.scm succeeds" 0 (car t))
    (test-assert "with a row for the evolve run" (string-contains (cdr t) (string-append "| " (basename ga) " | 1 | 8 x 2 |")))
    (test-assert "and one for the archive" (string-contains (cdr t) (string-append "| " (basename out) " | 3 | 200 |")))))

;; The humanoid from-scratch runs of docs/humanoid.md ("From scratch"), at a tiny size:
;; humanoid.scm --mirror --fitness steady for 2 generations, then --resume to 3, equal to a
;; run of 3 (the best and its summary), and humanoid-summaries.scm's row for it.
(let* ((a (temp-file "humanoid-2")) (b (temp-file "humanoid-3"))
       (args (lambda (gens out . more)
               (append (list "experiments/humanoid.scm" "--pop" "6" "--generations" gens "--seed" "2" "--threads" "2"
                             "--mirror" "--fitness" "steady" "--out" out)
                       more)))
       (r2 (apply example (args "2" a)))
       (r3 (apply example (args "3" a "--resume")))
       (one (apply example (args "3" b)))
       (summary (lambda (dir) (call-with-input-file (string-append dir "/summary.scm") read)))
       (t (example "experiments/humanoid-summaries.scm" a b)))
  (test-equal "experiments/humanoid.scm --mirror --fitness steady succeeds" 0 (car r2))
  (test-equal "and --resume to 3 generations" 0 (car r3))
  (test-equal "as does one run of 3" 0 (car one))
  (test-equal "the resumed run's best is the uninterrupted run's"
    (call-with-input-file (string-append b "/best.gp") get-string-all)
    (call-with-input-file (string-append a "/best.gp") get-string-all))
  (test-equal "so is its walk" (assq-ref (summary b) 'best) (assq-ref (summary a) 'best))
  (test-equal "the summary records the steady task's 5 ms step" 0.005 (assq-ref (summary a) 'step))
  (test-eq "and the mirror" #t (assq-ref (summary a) 'mirror))
  (test-equal "experiments/humanoid-summaries.scm succeeds" 0 (car t))
  (test-assert "with a row per run" (string-contains (cdr t) (string-append "| " (basename b) " | 2 | 6 x 3 |")))
  (test-assert "and the count of walking runs" (string-contains (cdr t) "of 2 runs walk at least 10 m")))

;; The shared command line ((evomotion script), docs/scheme.md "Example scripts"): every
;; evolving example takes --help, --out, --overwrite and --resume the same way.
(define (file-text f) (call-with-input-file f get-string-all))
(define (stats-lines dir)
  (filter (lambda (line) (and (not (string-null? line)) (char-numeric? (string-ref line 0))))
          (string-split (file-text (string-append dir "/stats.tsv")) #\newline)))
(define (stats-rows dir) (length (stats-lines dir)))
(for-each
 (lambda (name)
   (let ((r (example name "--help")))
     (test-equal (string-append name " --help exits 0") 0 (car r))
     (test-assert (string-append name " --help lists the run options and the defaults")
       (and (string-contains (cdr r) (string-append "usage: evomotion " name))
            (string-contains (cdr r) "--out DIR") (string-contains (cdr r) "--overwrite")
            (string-contains (cdr r) "--resume") (string-contains (cdr r) "(default out/")))))
 '("walk.scm" "stand.scm" "track.scm" "balance.scm" "steps.scm" "custom-fitness.scm" "hand-seed.scm"
   "batch.scm" "quartic.scm"))
(let ((r (example "walk-clip.scm" "--help")))
  (test-equal "walk-clip.scm --help exits 0" 0 (car r))
  (test-assert "and lists its own options, not the run options"
    (and (string-contains (cdr r) "--stride F") (not (string-contains (cdr r) "--resume")))))
(for-each
 (lambda (args want)
   (let ((r (apply example "walk.scm" args)))
     (test-equal (format #f "walk.scm ~a exits 2" args) 2 (car r))
     (test-assert (format #f "walk.scm ~a says ~s" args want) (string-contains (cdr r) want))))
 '(("--pop" "abc") ("--generations" "0") ("--bogus") ("--pop") ("--seed" "1" "--seed" "2") ("stray")
   ("--resume" "--overwrite") ("--overwrite=yes"))
 '("walk.scm: --pop expects a positive integer, not \"abc\"" "--generations expects a positive integer, not \"0\""
   "walk.scm: no option --bogus" "--pop needs a value" "--seed is given twice" "unexpected argument \"stray\""
   "give one" "--overwrite takes no value"))
;; A second run into the same --out: refused with the ways on; --resume continues it to
;; --generations, keeping the generations it had; --overwrite starts again; --resume with
;; nothing to continue is refused.
(let* ((out (temp-file "walk-again"))
       (tiny '("--pop" "8" "--max-steps" "100" "--threads" "2"))
       (run (lambda args (apply example "walk.scm" (append tiny (list "--out" out) args))))
       (first (run "--generations" "2")))
  (test-equal "walk.scm: a first run" 0 (car first))
  (test-assert "ends naming its files and the report to open"
    (string-contains (cdr first) (string-append "wrote " out "/: report.html, best.gp")))
  (test-assert "and the report to open" (string-contains (cdr first) (string-append "open " out "/report.html in a browser")))
  (let ((again (run "--generations" "2")))
    (test-equal "walk.scm: a second run into the same --out is refused" 2 (car again))
    (test-assert "naming the run there and the ways on"
      (and (string-contains (cdr again) (string-append out "/checkpoints already holds a run"))
           (string-contains (cdr again) "--resume continues it, --overwrite replaces it"))))
  (let* ((before (stats-lines out))
         (resumed (run "--resume" "--generations" "3")))
    (test-equal "walk.scm --resume --generations 3 continues it" 0 (car resumed))
    (test-equal "to generation 3" 3 (stats-rows out))
    (test-equal "keeping the generations it had" before (list-head (stats-lines out) 2)))
  (let ((over (run "--overwrite" "--generations" "1")))
    (test-equal "walk.scm --overwrite starts again" 0 (car over))
    (test-equal "its one generation replaces the run" 1 (stats-rows out))))
(let ((r (example "walk.scm" "--resume" "--out" (temp-file "nothing"))))
  (test-equal "walk.scm --resume with no run in --out is refused" 2 (car r))
  (test-assert "saying there is nothing to continue" (string-contains (cdr r) "holds no checkpoints to continue")))
;; batch.scm --resume: every run of the sweep continues from its own directory.
(let* ((out (temp-file "batch-resume"))
       (r1 (example "batch.scm" "--pop" "6" "--generations" "1" "--seeds" "1" "--out" out))
       (r2 (example "batch.scm" "--pop" "6" "--generations" "2" "--seeds" "1" "--out" out "--resume")))
  (test-equal "batch.scm: a sweep" 0 (car r1))
  (test-equal "batch.scm --resume --generations 2" 0 (car r2))
  (test-equal "continues each run in its own directory" 2 (stats-rows (string-append out "/t5-s1"))))
;; make run (tools/run-main): a second run starts again (--overwrite), unless told --resume.
(let* ((root (temp-file "run-main"))
       (bin (dirname (dirname (evomotion-binary)))))
  (mkdir root)
  (mkdir (string-append root "/tools"))
  (copy-file (string-append examples-dir "/../tools/run-main") (string-append root "/tools/run-main"))
  (symlink examples-dir (string-append root "/examples"))
  (symlink bin (string-append root "/build"))
  (let* ((go (lambda args
               (run-command (string-join (append (list "bash" (string-append root "/tools/run-main") "build"
                                                       "--pop" "6" "--max-steps" "80" "--threads" "2")
                                                 args '("2>&1"))
                                         " "))))
         (r1 (go "--generations" "2"))
         (r2 (go "--generations" "1"))
         (rows-2 (stats-rows (string-append root "/out/walk")))
         (r3 (go "--resume" "--generations" "3")))
    (test-equal "tools/run-main: a first run" 0 (car r1))
    (test-equal "a second run starts again" 0 (car r2))
    (test-equal "and replaces out/walk" 1 rows-2)
    (test-equal "run-main --resume --generations 3" 0 (car r3))
    (test-equal "continues it" 3 (stats-rows (string-append root "/out/walk")))))

(test-exit "examples")
