;;; Files that stand alone (docs/sim.md, "Files that stand alone"; issue 34, step 4): a .gp
;;; file or checkpoint over a figure other than the Sims creature carries it as its creature
;;; form, so read-controller, replay, report-run and resume work on it in a fresh process, with
;;; no script run first and no #:task. Files without it read as before, and where the figure
;;; is missing the error says so and how to give it.
(use-modules (srfi srfi-64) (srfi srfi-1) (srfi srfi-11) (ice-9 textual-ports) (ice-9 regex)
             (evomotion) (harness))

(test-begin "standalone")

(define gallery
  ;; tests/data -> the source tree's examples/gallery
  (string-append (dirname (dirname (or (getenv "EVO_TEST_DATA") "tests/data"))) "/examples/gallery"))
(define stand-gp (string-append gallery "/stand.gp"))

(define (task-inputs t) (creature-inputs (task-creature t)))
(define (controller-inputs c) (operator-set-inputs (controller-operators c)))
(define (file-text file) (call-with-input-file file get-string-all))
(define (write-text file text) (call-with-output-file file (lambda (port) (display text port))))

(define (run-script text)
  "Run TEXT as a script in a fresh evomotion process: (EXIT-STATUS . OUTPUT), stderr included."
  (let ((file (temp-file "script.scm")))
    (write-text file text)
    (run-command (string-append (evomotion-binary) " " file " 2>&1"))))

;; Before anything here builds a figure: this process knows only the Sims creature.
(test-group "the gallery's standing humanoid in a fresh process"
  (test-assert "the mocap figure is not registered yet"
    (not (memq 'mocapbank-walk (known-creatures))))
  (let* ((c (read-controller stand-gp))
         (t (controller-task c)))
    ;; The file names its creature mocapbank-walk+balance, as tasks with the balance sensors
    ;; named their figure before the sensors were a task setting: it reads as the figure's own.
    (test-eq "read-controller gives its figure, under the figure's own name" 'mocapbank-walk (controller-creature c))
    (test-eq "controller-task: stand-task" 'stand-task (task-name t))
    (test-eq "over the file's figure" 'mocapbank-walk (task-creature-name t))
    (test-assert "with the balance sensors" (assq-ref (task-settings t) 'balance-sensors))
    (test-equal "the controller reads the task's inputs" (task-inputs t) (controller-inputs c))
    (test-equal "with its DOFs" (controller-dofs c) (task-dofs t))
    (let-values (((f run) (replay stand-gp)))
      (test-equal "replay: the gallery's trajectory hash" 11208614369226663795 (run-trajectory-hash run))
      (test-equal "and the file's fitness" (assq-ref (controller-meta c) 'fitness) f))))

(test-group "a file without its figure reads as before, and says what is missing"
  (let* ((old (temp-file "old-stand.gp"))
         (text (regexp-substitute/global #f "\n    \\(creature-form [^\n]*\\)\\)\\)\n" (file-text stand-gp)
                                         'pre "))\n" 'post)))
    (test-assert "the copy has no creature form" (not (string-contains text "creature-form")))
    (write-text old text)
    (let ((r (run-script (format #f "(use-modules (evomotion)) (read-controller ~s)" old))))
      (test-assert "read-controller fails in a fresh process" (not (zero? (car r))))
      (test-assert "naming the creature" (string-contains (cdr r) "mocapbank-walk+balance"))
      (test-assert "saying the file does not carry its figure" (string-contains (cdr r) "does not carry its figure"))
      (test-assert "and how to give it" (string-contains (cdr r) "#:creature")))
    (test-assert "with the figure known it reads as before: the same controller"
      (controller=? (read-controller stand-gp) (read-controller old)))
    (test-equal "its metadata is the file's own"
      (alist-delete 'creature-form (controller-meta (read-controller stand-gp)))
      (controller-meta (read-controller old)))))

(define figure
  (bvh->creature (evomotion-data-file "mocap/mocapbank-walk.bvh")
                 #:limits (evomotion-data-file "mocap/mocapbank-walk.limits")))
(define task (task-with walk-task #:creature figure #:max-steps 40))
(define walk-task-over-figure (task-with walk-task #:creature figure))

(define (first-checkpoint-text cp) (file-text (car (checkpoint-files cp))))

(define (old-style text figure)
  "TEXT as evomotion wrote it before the sensors were a task setting: the balance sensors'
creature named FIGURE+balance, with no (sensors ...) form (in a checkpoint, whose forms are
strings, a line break is written \\n)."
  (let* ((text (regexp-substitute/global #f (format #f "\\(creature ~a\\)(\n|\\\\n)  \\(sensors balance\\)" figure) text
                                         'pre (format #f "(creature ~a+balance)" figure) 'post))
         (text (regexp-substitute/global #f (format #f "\\(creature ~a( |\n|\\\\n)" figure) text
                                         'pre (format #f "(creature ~a+balance" figure) 1 'post)))
    text))

(define (rewrite-checkpoint file edit)
  "Rewrite checkpoint FILE's body with EDIT, its checksum recomputed as the writer computes it."
  (let* ((text (file-text file))
         (body (edit (substring text 0 (string-contains text "(checksum "))))
         (tail (substring text (string-contains text "(end "))))
    (write-text file (string-append body (format #f "(checksum ~s)\n" ((@ (evomotion primitives) %text-checksum) body)) tail))))

(test-group "the balance sensors are a task setting: the creature keeps its name"
  (test-eq "stand-task's creature is the Sims creature, named sims" 'sims (task-creature-name stand-task))
  (test-assert "with the balance inputs" (member '(pitch root) (task-inputs stand-task)))
  (test-assert "which walk-task, over the same figure, does not offer" (not (member '(pitch root) (task-inputs walk-task))))
  (test-assert "the task printer shows the figure's name"
    (string-contains (format #f "~a" stand-task) "stand-task sims"))
  (let ((on (task-with walk-task #:creature figure #:balance-sensors #t)))
    (test-eq "a BVH figure under balance-sensors keeps its name" 'mocapbank-walk (task-creature-name on))
    (test-assert "and offers the balance inputs" (member '(pitch hips) (task-inputs on)))
    (test-eq "switched off again: the same name" 'mocapbank-walk
      (task-creature-name (task-with on #:balance-sensors #f)))
    (test-equal "the registry's figure is the figure alone: its own inputs"
      (task-inputs walk-task-over-figure) (creature-inputs 'mocapbank-walk)))
  (let* ((dir (temp-file "stand-bvh"))
         (cp (string-append dir "/cp"))
         (out (string-append dir "/out"))
         (stand (task-with stand-task #:creature figure #:max-steps 40))
         (best (string-append out "/best.gp")))
    (evolve stand #:pop 6 #:generations 3 #:seed 5 #:checkpoint cp #:out out #:progress #f)
    (test-assert "best.gp names the figure and the sensor groups it reads"
      (string-contains (file-text best) "(creature mocapbank-walk)\n  (sensors balance)\n"))
    (test-assert "and records the figure, named as it is"
      (string-contains (file-text best) "(creature-form (creature mocapbank-walk "))
    (test-assert "so do the checkpoint's controllers"
      (string-contains (first-checkpoint-text cp) "(creature mocapbank-walk)\n  (sensors balance)\n"))
    (test-assert "read back here, the same controller, over the task's inputs"
      (let ((c (read-controller best)))
        (and (eq? 'mocapbank-walk (controller-creature c)) (equal? (task-inputs stand) (controller-inputs c)))))
    (let ((r (run-script (format #f "(use-modules (evomotion))
(define c (read-controller ~s))
(format #t \"creature ~~a~~%\" (controller-creature c))
(call-with-values (lambda () (replay ~s)) (lambda (f run) (format #t \"replay ~~a~~%\" f)))" best best))))
      (test-equal "in a fresh process best.gp reads and replays" 0 (car r))
      (test-assert "as the figure's own creature" (string-contains (cdr r) "creature mocapbank-walk\n"))
      (test-assert "to its recorded fitness"
        (string-contains (cdr r) (format #f "replay ~a" (assq-ref (controller-meta (read-controller best)) 'fitness)))))
    (let ((old (temp-file "old-style.gp")))
      (write-text old (old-style (file-text best) "mocapbank-walk"))
      (test-assert "an old-style copy names mocapbank-walk+balance" (string-contains (file-text old) "(creature mocapbank-walk+balance)"))
      (test-assert "and reads as the same controller" (controller=? (read-controller best) (read-controller old)))
      (let ((r (run-script (format #f "(use-modules (evomotion))
(call-with-values (lambda () (replay ~s)) (lambda (f run) (format #t \"replay ~~a~~%\" f)))" old))))
        (test-assert "which replays to the recorded fitness in a fresh process"
          (and (zero? (car r))
               (string-contains (cdr r) (format #f "replay ~a" (assq-ref (controller-meta (read-controller best)) 'fitness)))))))
    ;; an old-style checkpoint of generation 1 (creature mocapbank-walk+balance everywhere)
    (delete-file (string-append cp "/checkpoint-000002.scm"))
    (for-each (lambda (file) (rewrite-checkpoint file (lambda (body) (old-style body "mocapbank-walk"))))
              (checkpoint-files cp))
    (test-assert "the old-style checkpoint names mocapbank-walk+balance"
      (and (string-contains (first-checkpoint-text cp) "(creature mocapbank-walk+balance)")
           (string-contains (first-checkpoint-text cp) "(creature-form \"(creature mocapbank-walk+balance\\n")
           (not (string-contains (first-checkpoint-text cp) "(creature mocapbank-walk)"))))
    (let ((r (run-script (format #f "(use-modules (evomotion)) (resume ~s #:out ~s #:progress #f)"
                                 cp (string-append dir "/resumed")))))
      (test-equal "resumes in a fresh process" 0 (car r))
      (test-equal "to the uninterrupted run's stats.tsv"
        (file-text (string-append out "/stats.tsv")) (file-text (string-append dir "/resumed/stats.tsv")))
      (test-equal "and best.gp, written under the figure's name"
        (file-text best) (file-text (string-append dir "/resumed/best.gp"))))))

(test-group "an old-style Sims file, sims+balance, reads and replays"
  (let* ((dir (temp-file "sims-stand"))
         (out (string-append dir "/out"))
         (best (string-append out "/best.gp"))
         (old (string-append dir "/old.gp")))
    (evolve (task-with stand-task #:max-steps 40) #:pop 4 #:generations 1 #:seed 6 #:out out #:progress #f)
    (test-assert "best.gp: (creature sims) and (sensors balance)"
      (string-contains (file-text best) "(creature sims)\n  (sensors balance)\n"))
    (write-text old (old-style (file-text best) "sims"))
    (test-assert "the old-style copy" (string-contains (file-text old) "(creature sims+balance)\n  (operators"))
    (test-assert "reads as the same controller" (controller=? (read-controller best) (read-controller old)))
    (test-equal "and replays to the same fitness"
      (call-with-values (lambda () (replay best)) (lambda (f run) f))
      (call-with-values (lambda () (replay old)) (lambda (f run) f)))))

(test-group "files over the Sims creature carry no figure"
  (let ((dir (temp-file "sims")))
    (evolve (task-with walk-task #:max-steps 40) #:pop 4 #:generations 1 #:seed 2
            #:checkpoint (string-append dir "/cp") #:out (string-append dir "/out") #:progress #f)
    (test-assert "best.gp" (not (string-contains (file-text (string-append dir "/out/best.gp")) "creature-form")))
    (test-assert "checkpoint" (not (string-contains (file-text (string-append dir "/cp/checkpoint-000000.scm")) "creature-form")))))

(test-group "a run over a BVH figure, resumed and reported in a fresh process"
  (let* ((dir (temp-file "bvh"))
         (cp (string-append dir "/cp"))
         (out (string-append dir "/out")))
    (evolve task #:pop 6 #:generations 3 #:seed 3 #:checkpoint cp #:out out #:progress #f)
    ;; cut back to generation 1, as if interrupted there
    (delete-file (string-append cp "/checkpoint-000002.scm"))
    (test-assert "the checkpoint carries the figure"
      (string-contains (file-text (string-append cp "/checkpoint-000001.scm")) "(creature-form \"(creature mocapbank-walk"))
    (test-assert "best.gp carries the figure"
      (string-contains (file-text (string-append dir "/out/best.gp")) "(creature-form (creature mocapbank-walk"))
    (let ((r (run-script
              (format #f "(use-modules (evomotion))
(resume ~s #:out ~s #:progress #f)
(call-with-values (lambda () (replay ~s)) (lambda (f run) (format #t \"replay ~~a~~%\" f)))
(report-run ~s)
(display \"done\") (newline)"
                      cp (string-append dir "/resumed") (string-append out "/best.gp") out))))
      (test-equal "resume, replay and report-run work with no script run first" 0 (car r))
      (test-assert "to the end" (string-contains (cdr r) "done"))
      (test-assert "replay gives best.gp's fitness"
        (string-contains (cdr r) (format #f "replay ~a" (assq-ref (controller-meta (read-controller (string-append dir "/out/best.gp"))) 'fitness))))
      (test-equal "the resumed run ends as the uninterrupted one: stats.tsv"
        (file-text (string-append out "/stats.tsv")) (file-text (string-append dir "/resumed/stats.tsv")))
      (test-equal "and best.gp"
        (file-text (string-append out "/best.gp")) (file-text (string-append dir "/resumed/best.gp"))))
    (let ((r (run-command (string-append (evomotion-binary) " --report " dir "/out 2>&1"))))
      (test-equal "evomotion --report DIR" 0 (car r)))
    (let ((r (run-command (string-append (evomotion-binary) " --resume " cp " --generations 3 2>&1"))))
      (test-equal "evomotion --resume DIR" 0 (car r)))))

(test-group "a checkpoint without its figure resumes as before with #:task"
  (let* ((dir (temp-file "old-cp"))
         (cp (string-append dir "/cp")))
    (evolve task #:pop 6 #:generations 2 #:seed 3 #:checkpoint cp #:progress #f)
    (for-each (lambda (file)
                (let ((text (file-text file)))
                  ;; drop the header form (as a checkpoint written before it was recorded);
                  ;; the checksum is then recomputed as the writer computes it
                  (let* ((body (substring text 0 (string-contains text "(checksum ")))
                         (body (regexp-substitute/global #f "\n\\(creature-form \"[^\n]*\"\\)\n" body 'pre "\n" 'post))
                         (tail (substring text (string-contains text "(end "))))
                    (write-text file (string-append body (format #f "(checksum ~s)\n" ((@ (evomotion primitives) %text-checksum) body)) tail)))))
              (checkpoint-files cp))
    (test-assert "the copy's header has no creature form"
      (not (string-contains (file-text (car (checkpoint-files cp))) "\n(creature-form ")))
    (let ((r (run-script (format #f "(use-modules (evomotion)) (resume ~s #:generations 3 #:progress #f)" cp))))
      (test-assert "resume fails in a fresh process" (not (zero? (car r)))))
    (test-assert "with #:task it resumes"
      (result? (resume cp #:task task #:generations 3 #:progress #f)))))

(test-group "a resumed run writes its own #:out folder, which the checkpoint records"
  (let* ((out (temp-file "script-run"))
         (cp (string-append out "/checkpoints"))
         (saved (lambda (name) (file-text (string-append out "/" name))))
         (task (task-with walk-task #:max-steps 40 #:operators '(+ - * / sin))))
    (evolve task #:pop 6 #:generations 3 #:seed 4 #:checkpoint cp #:out out #:progress #f)
    (let ((best (saved "best.gp")) (stats (saved "stats.tsv")))
      (test-assert "the checkpoint records the task's operators"
        (string-contains (file-text (string-append cp "/checkpoint-000001.scm")) "\n(operators (+ - * / sin))\n"))
      (test-assert "and its #:out, relative to itself"
        (string-contains (file-text (string-append cp "/checkpoint-000001.scm")) "\n(out \"..\")\n"))
      ;; as if interrupted after generation 1: its result files not written yet
      (delete-file (string-append cp "/checkpoint-000002.scm"))
      (for-each (lambda (f) (delete-file (string-append out "/" f))) '("best.gp" "stats.tsv" "report.html"))
      (let* ((moved (temp-file "moved"))
             (copy (string-append moved "/checkpoints")))
        (mkdir moved)
        (mkdir copy)
        (copy-file (string-append cp "/checkpoint-000001.scm") (string-append copy "/checkpoint-000001.scm"))
        (let ((r (run-script (format #f "(use-modules (evomotion)) (resume ~s #:progress #f)" copy))))
          (test-equal "a copy of the run folder resumes" 0 (car r))
          (test-assert "writing its results in the copy (the checkpoint records #:out relative to itself)"
            (and (file-exists? (string-append moved "/best.gp"))
                 (string=? best (file-text (string-append moved "/best.gp")))))
          (test-assert "not into the original run's folder"
            (not (file-exists? (string-append out "/best.gp"))))))
      (let ((r (run-script (format #f "(use-modules (evomotion)) (resume ~s #:progress #f)" cp))))
        (test-equal "(resume DIR), as the Ctrl-C hint prints it, in a fresh process" 0 (car r))
        (for-each (lambda (f) (test-assert (string-append "writes " f) (file-exists? (string-append out "/" f))))
                  '("best.gp" "stats.tsv" "report.html"))
        (test-equal "best.gp as the uninterrupted run's (a task-with #:operators variant of walk-task)" best (saved "best.gp"))
        (test-equal "stats.tsv as the uninterrupted run's" stats (saved "stats.tsv"))))
    (delete-file (string-append out "/best.gp"))
    (test-assert "#:out #f writes none"
      (and (result? (resume cp #:out #f #:progress #f)) (not (file-exists? (string-append out "/best.gp")))))))

(test-group "every humanoid .gp of the gallery replays to its recorded fitness in a fresh process"
  ;; issue 31, part 6: (replay FILE) with no script run first and no #:task.
  (for-each
   (lambda (name)
     (let* ((file (string-append gallery "/" name))
            (r (run-script (format #f "(use-modules (evomotion)) (call-with-values (lambda () (replay ~s)) (lambda (f run) (write f)))"
                                   file))))
       (test-equal (string-append name ": replay exits 0") 0 (car r))
       (test-equal (string-append name ": the file's fitness")
         (assq-ref (controller-meta (read-controller file)) 'fitness)
         (catch #t (lambda () (call-with-input-string (cdr r) read)) (lambda args (cdr r))))))
   '("simbicon.gp" "simbicon-evolved.gp" "scratch-walk.gp" "track-walk.gp" "track-walk-pushed.gp" "track-run.gp")))

(test-exit "standalone")
