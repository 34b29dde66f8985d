;;; (evomotion observers): the observers evolve and resume put on a run (evomotion
;;; run-state), one per mechanism that watches or steers the loop, in the order they are
;;; called: the progress lines (#:progress), the generation view (#:view), the #:on-generation
;;; hook, the live run's hook (start-evolve: current-live-hook) and the checkpoint writer
;;; (#:checkpoint DIR). A mechanism added to the loop is an observer here and one line of
;;; run-observers.
(define-module (evomotion observers)
  #:use-module (evomotion operators)
  #:use-module (evomotion tasks)
  #:use-module (evomotion checkpoints)
  #:use-module (evomotion edits)
  #:use-module (evomotion lineage)
  #:use-module (evomotion progress)
  #:use-module (evomotion provenance)
  #:use-module (evomotion run-state)
  #:use-module (srfi srfi-1)
  #:export (make-run
            recorded-out))

(define* (make-run task #:key (checkpoint-dir #f) (keep 3) (threads 0) (progress? #f) (view? #f)
                   (on-generation #f) lineage (champion #f) (out #f))
  "A run state of TASK not started, with the observers of evolve's and resume's keywords:
the progress lines (PROGRESS?), the generation view (VIEW?), ON-GENERATION, a live run's hook
and the checkpoint writer (CHECKPOINT-DIR)."
  (make-run-state task #:checkpoint-dir checkpoint-dir #:keep keep #:threads threads
                  #:progress? progress? #:lineage lineage #:champion champion #:out out
                  #:observers (run-observers task #:progress? progress? #:view (view-hook view? task)
                                             #:on-generation on-generation
                                             #:checkpoint? (and checkpoint-dir #t))))

(define* (run-observers task #:key progress? view on-generation checkpoint?)
  "The observers of a run of TASK: progress lines when PROGRESS?, VIEW (a view procedure, or
#f), the ON-GENERATION hook (or #f), the live hook of a live run, and the checkpoint writer
when CHECKPOINT?."
  (let ((live (current-live-hook)))
    (filter identity
            (list (and progress? progress-observer)
                  (and view (view-observer view))
                  (and on-generation (on-generation-observer on-generation))
                  (and live (live-observer live))
                  (and checkpoint? (checkpoint-observer))))))

;;; Reporting (after-evaluation)

(define progress-observer
  ;; One progress line per generation, with the task's summary of the best run.
  (make-observer 'progress
    'after-evaluation
    (lambda (run)
      (let* ((task (run-state-task run)) (entry (run-state-entry run)) (g (run-state-generation run))
             (best (assq-ref entry 'best-index)))
        (progress-line entry (run-state-history run)
                       (/ (- (get-internal-real-time) (run-state-clock run)) 1.0 internal-time-units-per-second)
                       (run-state-port run)
                       (run-state-generations run)
                       (eta g (run-state-first run) (run-state-generations run) (run-state-begun run))
                       #:summary (let ((summarise (task-summary task)))
                                   (and summarise (summarise (vector-ref (run-state-records run) best)))))))))

(define (view-hook view? task)
  "The #:view procedure of the loop for TASK: the installed generation view
(set-generation-view!, installed by (evomotion viewer), loaded here on first use) when VIEW?
and TASK simulates, else #f."
  (and view? (task-def task)
       (or (generation-view)
           (begin (resolve-interface '(evomotion viewer)) (generation-view)))))

(define (view-observer view)
  "Show each generation's best with VIEW, (VIEW BEST TASK G FITNESS TERMS)."
  (make-observer 'view
    'after-evaluation
    (lambda (run)
      (let ((task (run-state-task run)) (entry (run-state-entry run)))
        (view (best-controller (run-state-population run) (run-state-fitness run) entry task
                               (run-state-settings run) (run-state-lineage run))
              task (run-state-generation run) (assq-ref entry 'best) (assq-ref entry 'terms))))))

;;; Steering (before-checkpoint)

(define (call-on-generation hook entry population)
  "Call the #:on-generation HOOK with the history ENTRY, and with the generation's POPULATION
vector too when HOOK takes two arguments."
  (let ((arity (procedure-minimum-arity hook)))
    (if (and arity (or (>= (car arity) 2) (and (< (car arity) 2) (>= (+ (car arity) (cadr arity)) 2))))
        (hook entry population)
        (hook entry))))

(define (on-generation-observer hook)
  "#:on-generation HOOK: called with each generation's entry (and population); 'stop stops."
  (make-observer 'on-generation
    'before-checkpoint
    (lambda (run)
      (when (eq? (call-on-generation hook (run-state-entry run) (run-state-population run)) 'stop)
        (run-state-stop! run)))))

(define (live-observer live)
  "A live run's hook LIVE (evomotion live): told of the start and of each generation, it
answers 'stop or the edits queued from the REPL, which act from the next generation on."
  (make-observer 'live
    'start
    (lambda (run)
      (live 'start (run-state-task run) (run-state-settings run) (run-state-first run)))
    'before-checkpoint
    (lambda (run)
      (let* ((g (run-state-generation run))
             (answer (live 'generation g (run-state-population run) (run-state-fitness run) (run-state-entry run))))
        (cond ((pair? answer)
               (set-run-state-settings! run (settings-with-edits (run-state-settings run)
                                                                 (map (lambda (e) (cons (+ g 1) e)) answer))))
              ((eq? answer 'stop) (run-state-stop! run)))))))

;;; The checkpoint writer (checkpoint, end, unwind)

(define (full-path path)
  "PATH made absolute, symbolic links resolved when it exists."
  (or (false-if-exception (canonicalize-path path))
      (if (absolute-file-name? path) path (string-append (getcwd) "/" path))))

(define (relative-path from to)
  "The path of directory TO relative to directory FROM (both absolute): \"..\" for FROM's
parent, \"../out\" for a sibling, \".\" for FROM itself."
  (let loop ((a (filter (lambda (c) (not (string-null? c))) (string-split from #\/)))
             (b (filter (lambda (c) (not (string-null? c))) (string-split to #\/))))
    (if (and (pair? a) (pair? b) (string=? (car a) (car b)))
        (loop (cdr a) (cdr b))
        (let ((parts (append (map (lambda (x) "..") a) b)))
          (if (null? parts) "." (string-join parts "/"))))))

(define (recorded-out out checkpoint-dir)
  "What a checkpoint in CHECKPOINT-DIR records of the run's #:out OUT: its path relative to
CHECKPOINT-DIR (\"..\" for a script's OUT/checkpoints), so that a run folder moved elsewhere
(or a run and its rerun in other folders) records the same; #f when there is no OUT."
  (and out (relative-path (full-path checkpoint-dir) (full-path out))))

(define (checkpoint-observer)
  "Write each generation's checkpoint into the run's checkpoint directory on a thread of its
own (checkpoint-writer-start!) while the next generation is bred and evaluated; the run ends
(and the loop is left, by an error too) only once the last one is complete."
  (let ((writer (make-checkpoint-writer)))
    (make-observer 'checkpoint
      'checkpoint
      (lambda (run)
        (let* ((task (run-state-task run))
               (dir (run-state-checkpoint-dir run))
               (settings (run-state-settings run))
               (g (run-state-generation run))
               (fitness (run-state-fitness run))
               (history (run-state-history run))
               (pop (run-state-population run))
               (keep (run-state-keep run))
               (ancestry (lineage-records (run-state-lineage run)))
               (champion (champion->datum (run-state-champion run)))
               (steady (run-state-steady run))
               (figure (figure-text task))
               (ops (and (task-def task) (operator-set-names (task-operators task))))
               (out (recorded-out (run-state-out run) dir)))
          (checkpoint-writer-start!
           writer (lambda ()
                    (write-checkpoint dir #:task-name (task-name task)
                                      #:task-settings (task-settings task) #:creature-form figure
                                      #:operators ops #:out out #:settings settings
                                      #:generation g #:fitness fitness #:history history
                                      #:population pop #:keep keep #:lineage ancestry
                                      #:champion champion #:steady steady)))))
      'end (lambda (run) (checkpoint-writer-await! writer))
      'unwind (lambda (run) (checkpoint-writer-close! writer)))))
