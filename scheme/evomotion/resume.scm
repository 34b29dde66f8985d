;;; (evomotion resume): resume, which continues a checkpointed run exactly as the uninterrupted
;;; run would have ended (docs/scheme.md, "Checkpoints"): the checkpoint chosen (the newest
;;; readable one), the task it names found again, the loop (evomotion generations) run on.
(define-module (evomotion resume)
  #:use-module (evomotion primitives)
  #:use-module (evomotion errors)
  #:use-module (evomotion operators)
  #:use-module (evomotion tasks)
  #:use-module (evomotion task-run)
  #:use-module (evomotion checkpoints)
  #:use-module (evomotion edits)
  #:use-module (evomotion lineage)
  #:use-module (evomotion result)
  #:use-module (evomotion provenance)
  #:use-module (evomotion run-state)
  #:use-module (evomotion observers)
  #:use-module (evomotion generations)
  #:use-module (evomotion steady-state)
  #:use-module (evomotion tune-between)
  #:use-module (evomotion run-arguments)
  #:use-module (srfi srfi-1)
  #:use-module (ice-9 format)
  #:export (resume))

;;; resume

(define*/checked (resume dir #:key (task #f) (threads 0) (on-generation #f) (out 'recorded) (progress #t) (keep 3)
                 (generations #f) (view #f) (edits #f) #:allow-other-keys #:rest keywords)
  "Continue the run checkpointed in DIR and return its result, exactly as the uninterrupted run
would have ended. The task is the one registered under the name the checkpoint records
(walk-task, balance-task, or any registered with register-task!), with the checkpoint's task
settings applied; #:task gives it explicitly instead. If the newest checkpoint cannot be read
or is inconsistent, resume says why and uses the previous one. #:generations (a positive
integer) extends (or shortens) the run. #:view #t as in evolve. #:out DIR writes the result
files there as evolve's #:out does; #:out 'recorded, the default, writes them to the run's own
#:out, which the checkpoint records (nowhere for a checkpoint that records none), and #:out #f
writes none.
#:threads, #:on-generation, #:progress and #:keep are as in evolve. The run locks DIR while it
runs. #:edits, a list of run edits whose start is the checkpoint's own (the edits of a later
checkpoint of the same run, say), replaces them: replay-run resumes the oldest checkpoint with
the newest one's edits."
  (check-keywords "resume" resume keywords)
  (when edits (check-edits "resume" edits))
  (check-checkpoint-directory dir "resume" "the checkpoint directory")
  (require-argument "resume" (or (not task) (task? task)) "#:task must be #f or a task" task)
  (check-run-arguments "resume" threads on-generation (and (not (eq? out 'recorded)) out) progress keep view)
  (require-argument "resume" (or (not generations) (exact-in? generations 1 #f))
                    "#:generations must be #f (the checkpoint's) or a positive integer" generations)
  (unless (file-exists? dir)
    (raise-usage-error "resume" "the checkpoint directory ~s does not exist" dir))
  (when (null? (checkpoint-files dir))
    (raise-usage-error "resume" "~s holds no checkpoint files (checkpoint-NNNNNN.scm): nothing to resume" dir))
  (unless (eq? out 'recorded) (check-out-directory "resume" out))    ; last: it creates the directory
  (call-with-checkpoint-lock dir "resume"
    (lambda () (resume-locked dir task threads on-generation out progress keep generations view edits))))

(define (resume-locked dir task threads on-generation out progress keep generations view edits)
  "resume, once its arguments are checked and DIR is locked."
  (let loop ((files (checkpoint-files dir)) (reasons '()))
    (when (null? files)
      (throw 'evomotion-error "resume" "~A"
             (list (format #f "no readable checkpoint in ~a:~{~%  ~a~}" dir (reverse reasons))) #f))
    (let* ((file (car files))
           (peek (catch #t (lambda () (checkpoint-header file)) (lambda args #f)))
           ;; A task that is not registered is not a fault of the file: say so, at once.
           (t (and peek (resolve-task task peek)))
           (header (and t
                        (catch #t
                          (lambda ()
                            (cons t (read-checkpoint file
                                                     (lambda (text) (%string->controller text (task-operators t) file))
                                                     #:dofs (task-dofs t))))
                          (lambda (key . args)
                            (let ((why (condition-text (cons key args))))
                              (format #t "resume: cannot use ~a: ~a~%" file why)
                              (set! reasons (cons why reasons)))
                            #f)))))
      (when (not peek)
        (format #t "resume: cannot use ~a: its header is unreadable~%" file)
        (set! reasons (cons (format #f "~a: its header is unreadable" file) reasons)))
      (if (not header)
          (begin
            (unless (null? (cdr files)) (format #t "resume: using the previous checkpoint ~a~%" (cadr files)))
            (loop (cdr files) reasons))
          (let* ((t (car header))
                 (cp (cdr header))
                 ;; the run's own #:out, recorded in the checkpoint, unless #:out was given
                 (out (if (eq? out 'recorded)
                          (let ((o (out-of-checkpoint peek dir)))
                            (when o (check-out-directory "resume" o))
                            o)
                          out))
                 (settings (let ((s (checkpoint-ref cp 'settings)))
                             (if generations
                                 (cons (cons 'generations generations) (alist-delete 'generations s))
                                 s)))
                 (settings (if edits (resume-edits file settings edits) settings))
                 (g (checkpoint-ref cp 'generation))
                 (pop (checkpoint-ref cp 'population))
                 (fitness (checkpoint-ref cp 'fitness))
                 (history (checkpoint-ref cp 'history))
                 (start (get-internal-real-time))
                 (lineage (data->lineage-table (or (checkpoint-ref cp 'lineage) '())))
                 (champion (datum->champion (checkpoint-ref cp 'champion) t file))
                 (result
                  (with-interrupts
                   (lambda ()
                     (cond
                      ((>= (+ g 1) (assq-ref settings 'generations))
                       (rescore-final t settings g pop fitness history lineage champion))
                      ((steady-state-settings? settings)
                       ;; the children in flight at the checkpoint are sent again, in id order
                       (run-loop (make-run t #:checkpoint-dir dir #:keep keep #:threads threads
                                           #:on-generation on-generation #:progress? progress
                                           #:view? view #:lineage lineage #:champion champion #:out out)
                                 g pop (assq-ref settings 'max-size) history settings #f 0
                                 #:steady (list #f fitness (checkpoint-ref cp 'steady))))
                      (else
                         (let ((options (generation-breed-options (settings-at settings (+ g 1)) pop (last history))))
                           (call-with-values (lambda () (%breed (assq-ref settings 'seed) g pop fitness options))
                             (lambda (next counts origins)
                               ;; An interrupted tune leaves the population as bred: the run's
                               ;; first evaluation then stops at once (a fresh evaluator caches nothing).
                               (let ((tuned (or (tune-into t settings g pop (last history) next origins threads progress)
                                                (cons next origins))))
                                 (run-loop (make-run t #:checkpoint-dir dir #:keep keep #:threads threads
                                                     #:on-generation on-generation #:progress? progress
                                                     #:view? view #:lineage lineage #:champion champion #:out out)
                                           (+ g 1) (car tuned) (assq-ref options 'max-size) history
                                           settings (cdr tuned))))))))))))
            (when out
              (write-result result out #:seconds (seconds-since start) #:threads (thread-count threads))
              (when progress (print-written out)))
            result)))))

(define (resume-edits file settings edits)
  "SETTINGS with EDITS for its recorded edits, which must begin with those SETTINGS (read from
checkpoint FILE) records."
  (check-edits "resume" edits)
  (let ((own (settings-edits settings)))
    (unless (and (<= (length own) (length edits)) (equal? own (list-head edits (length own))))
      (raise-usage-error "resume" "#:edits must begin with the edits checkpoint ~a records: ~s" file own))
    (let ((s (settings-with-edits (alist-delete 'edits settings) edits)))
      (check-edited-settings "resume" s)
      s)))

(define (out-of-checkpoint header dir)
  "The #:out directory checkpoint HEADER records, relative to DIR, the checkpoint directory
it is resumed from; #f when it records none."
  (let ((recorded (assq-ref header 'out)))
    (and (string? recorded) (not (string-null? recorded))
         (if (absolute-file-name? recorded) recorded (string-append dir "/" recorded)))))

(define (resolve-task given header)
  "The task to resume with: GIVEN, or the one registered under the checkpoint's task name, with
the checkpoint's task settings applied (stored-task-settings: a checkpoint that does not
record its friction model ran on force-limit)."
  (let* ((name (assq-ref header 'task))
         (base (or given (and (symbol? name) (find-task name))
                   (raise-usage-error "resume"
                                      "the checkpoint's task ~s is not registered (registered: ~a); (register-task! TASK '~a) with the task the run used, or pass #:task"
                                      name (string-join (map symbol->string (sort (registered-tasks) (lambda (a b) (string<? (symbol->string a) (symbol->string b))))) " ")
                                      name))))
    (if (task-def base)
        ;; a checkpoint that carries its figure (creature-form "TEXT") runs on it, and one that
        ;; records its operators (operators NAME ...) on those (a config run's, a task-with
        ;; #:operators variant's)
        (let* ((t (task-with-figure base (let ((text (assq-ref header 'creature-form))) (and (string? text) text))))
               (ops (assq-ref header 'operators))
               (t (if (and (list? ops) (pair? ops) (every symbol? ops)
                           (not (equal? ops (operator-set-names (task-operators t)))))
                      (task-with t #:operators ops)
                      t)))
          (task-with t #:settings (stored-task-settings (or (assq-ref header 'task-settings) '()))))
        base)))

(define (rescore-final task settings g pop fitness history lineage champion)
  "The result of a run that had already finished at checkpoint generation G (CHAMPION: its hall
of fame)."
  (let* ((entry (last history))
         (best (vector-ref pop (assq-ref entry 'best-index)))
         (run (task-run task best)))
    (let ((state (make-run-state task #:lineage lineage #:champion champion))
          (records (make-vector (vector-length pop) #f)))  ; the best's alone is kept
      (vector-set! records (assq-ref entry 'best-index) run)
      (run-state-scored! state g pop fitness records entry history settings #f)
      (finish-run state settings history #t #t #f))))
