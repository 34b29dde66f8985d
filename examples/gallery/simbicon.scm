;;; examples/gallery/simbicon.scm: SIMBICON (Yin, Loken and van de Panne 2007) written as an
;;; evomotion controller for DeepMimic's humanoid, and the search that tuned its gains.
;;;
;;;   evomotion examples/gallery/simbicon.scm --write FILE [--params table1|tuned | --values "V ..."]
;;;       writes the controller of a parameter set (or of the 20 values of a --search line, in
;;;       parameter-names' order) as a .gp file that replays by itself (its task,
;;;       humanoid-walk-task, and fitness in its metadata);
;;;   evomotion examples/gallery/simbicon.scm --check FILE
;;;       replays FILE without and with pushes (100 N for 0.2 s every 2 s) and prints what
;;;       humanoid-walk-summary reads from each run;
;;;   evomotion examples/gallery/simbicon.scm --search ITERATIONS [--from table1|tuned |
;;;       --values "V ..."] [--seed S] [--threads N] [--sigma S] [--push-seeds "1 ..."]
;;;       a (1+8) evolution strategy over the 20 parameters below, each candidate scored by
;;;       the worst of its walk without pushes and with the pushes of each push seed (default
;;;       1); prints one line per iteration.
;;;
;;; The controller is SIMBICON's state machine in the genome language (docs/humanoid.md): each
;;; leg's genomes switch on (stance) (the right leg swings while (stance) < 0) and on the
;;; time in the state, (state-time), against dT. Under humanoid-walk-task's SIMBICON control
;;; mode (docs/sim.md, "Control modes") a hip's pitch and roll genomes are world-frame leans:
;;; for the swing hip the thigh's, for the stance hip the torso's, whose torque the stance hip
;;; takes (tau_stance = -tau_torso - tau_swing).
;;;   swing hip pitch  -(theta_swh(phase) + cd (com-stance z) + cv (com-stance-vel z))
;;;   swing hip roll   hipl (mirrored) - (cdl (com-stance x) + cvl (com-stance-vel x))
;;;   stance hip pitch, roll: the torso's lean, tor and 0
;;;   swing hip yaw    kyaw (psi - (yaw root)), psi = -kx (pos x root): steer back to the line
;;;   knees, ankles    the state's constants, phase 0 before dT and phase 1 after
;;; Everything else holds 0 (the PD servos of DeepMimic's gains).
(use-modules (evomotion) (evomotion primitives) ((evomotion provenance) #:select (task-meta)) (ice-9 format) (ice-9 match) (srfi srfi-1))

(define parameter-names
  '(dT cd cv tor swh0 swk0 swa0 stk0 sta0 swh1 swk1 swa1 stk1 sta1 cdl cvl hipl kx kyaw kst))

;; SIMBICON's walk, Table 1 of Yin et al. 2007 (state 0 = before dT, state 1 = after; swing
;; hip angles in the paper's sign, flexion positive), with the coronal terms, heading gains
;; and kst, which the paper has no entry for, at neutral values.
(define table1
  '((dT . 0.3) (cd . 0.0) (cv . 0.2) (cd1 . 2.2) (cv1 . 0.0) (tor . 0.0)
    (swh0 . 0.4) (swk0 . -1.1) (swa0 . 0.2) (stk0 . -0.05) (sta0 . 0.2)
    (swh1 . -0.7) (swk1 . -0.05) (swa1 . 0.2) (stk1 . -0.1) (sta1 . 0.2)
    (cdl . 0.0) (cvl . 0.2) (hipl . 0.0) (kx . 0.0) (kyaw . 1.0) (kst . 1.0)))

;; The parameters the search of docs/humanoid.md ended on.
;; The parameters the search of docs/humanoid.md ended on (examples/gallery/simbicon.gp):
;; docs/data/humanoid/search-1.log, iteration 25, as printed (three decimals).
(define tuned
  '((dT . 0.149) (cd . 0.478) (cv . 0.096) (tor . 0.040)
    (swh0 . 0.431) (swk0 . -1.077) (swa0 . 0.272) (stk0 . 0.020) (sta0 . 0.051)
    (swh1 . 0.090) (swk1 . -0.015) (swa1 . 0.340) (stk1 . 0.131) (sta1 . 0.238)
    (cdl . -0.273) (cvl . 0.426) (hipl . -0.064) (kx . 0.198) (kyaw . 1.034) (kst . 0.702)))

(define (parameter-set name)
  (case name ((table1) table1) ((tuned) tuned)
    (else (error (format #f "simbicon.scm: unknown parameter set ~a (expected table1 or tuned)" name)))))

(define (num x) (number->string (exact->inexact x)))

(define (simbicon-text dof p)
  "The genome text of DOF (a symbol such as right_hip-x) under the parameters alist P."
  (define (v k) (num (assq-ref p k)))
  (define (phase a b) (format #f "(iflz (- (state-time) ~a) ~a ~a)" (v 'dT) (v a) (v b)))
  (let* ((name (symbol->string dof))
         (right (string-prefix? "right_" name))
         (left (string-prefix? "left_" name))
         (joint (and (or right left) (substring name (+ 1 (string-index name #\_))))))
    (define (side swing stance)
      ;; the right leg swings while (stance) < 0, the left while it is >= 0
      (if right (format #f "(iflz (stance) ~a ~a)" swing stance) (format #f "(iflz (stance) ~a ~a)" stance swing)))
    (cond
     ((not joint) "0")
     ((string=? joint "hip-x")
      (let* ((fb (lambda (cd cv) (format #f "(+ (* ~a (com-stance z)) (* ~a (com-stance-vel z)))" (v cd) (v cv))))
             ;; cd1 and cv1, when given, are state 1's feedback gains (Table 1 has one pair a state)
             (feedback (if (assq 'cd1 p)
                           (format #f "(iflz (- (state-time) ~a) ~a ~a)" (v 'dT) (fb 'cd 'cv) (fb 'cd1 'cv1))
                           (fb 'cd 'cv))))
        (side (format #f "(- 0 (+ ~a ~a))" (phase 'swh0 'swh1) feedback)
              (v 'tor))))
     ((string=? joint "hip-z")
      (side (format #f "(+ ~a (- 0 (+ (* ~a (com-stance x)) (* ~a (com-stance-vel x)))))"
                    (num (if right (assq-ref p 'hipl) (- (assq-ref p 'hipl)))) (v 'cdl) (v 'cvl))
            "0"))
     ((string=? joint "hip-y")
      (side (format #f "(* ~a (- (* ~a (pos x root)) (yaw root)))" (v 'kyaw) (num (- (assq-ref p 'kx)))) "0"))
     ((string=? joint "knee-x") (side (phase 'swk0 'swk1) (phase 'stk0 'stk1)))
     ((string=? joint "ankle-x") (side (phase 'swa0 'swa1) (phase 'sta0 'sta1)))
     (else "0"))))

(define (simbicon-controller task p)
  (let ((ops (task-operators task)))
    (make-controller (map (lambda (dof) (cons dof (string->genome (simbicon-text dof p) ops)))
                          (creature-dofs (task-creature task)))
                     #:creature (task-creature-name task))))

(define pushed-task (task-with humanoid-walk-task #:pushes '(100.0 2.0 0.2)))

(define (summary-line label run)
  (let ((s (humanoid-walk-summary run)))
    (format #f "~a: ~,2f s~a, forward ~,2f m, drift ~,2f m, ~a touchdowns, heading at most ~,1f deg, hash ~a"
            label (assq-ref s 'seconds) (if (assq-ref s 'fell) " (fell)" "") (assq-ref s 'forward)
            (assq-ref s 'drift) (assq-ref s 'touchdowns) (assq-ref s 'max-heading) (run-trajectory-hash run))))

;;; The search: (1+8)-ES with a 1/5th-style step size rule (x1.3 on success, x0.85 otherwise),
;;; each candidate the parent plus N(0, sigma^2) per parameter (dT's at 0.3 sigma, dT kept in
;;; [0.1, 0.6]). Score: the worst of the unpushed walk and the pushed ones, each
;;; min(forward, 16) + 3 seconds - 2 max(0, drift - 0.3) - 5 max(0, heading - 11.5 deg)
;;; + 10 if completed + 0.2 min(touchdowns, 40).
(define (walk-score run)
  (let* ((s (humanoid-walk-summary run))
         (secs (assq-ref s 'seconds)))
    (+ (min (assq-ref s 'forward) 16.0) (* 3 secs)
       (* -2 (max 0 (- (assq-ref s 'drift) 0.3)))
       (* -5 (max 0 (- (* (assq-ref s 'max-heading) (/ 3.141592653589793 180)) 0.2)))
       (if (assq-ref s 'fell) 0 10)
       (* 0.2 (min (assq-ref s 'touchdowns) 40)))))

(define (evaluate-all task controllers threads)
  (let ((ev (%make-evaluator (task-def task) threads)))
    (vector->list (%evaluate ev (list->vector controllers) #f (lambda (start end records) #t)))))

(define (search from iterations seed threads sigma0 push-seeds)
  (define rng (seed->random-state seed))
  (define (candidate parent sigma)
    (map (lambda (kv)
           (let* ((k (car kv)) (x (+ (cdr kv) (* (random:normal rng) sigma (if (eq? k 'dT) 0.3 1.0)))))
             (cons k (if (eq? k 'dT) (max 0.1 (min 0.6 x)) x))))
         parent))
  (define (scores params)
    (let* ((cs (map (lambda (p) (simbicon-controller humanoid-walk-task p)) params))
           (runs (map (lambda (t) (evaluate-all t cs threads))
                      (cons humanoid-walk-task
                            (map (lambda (ps) (task-with pushed-task #:push-seed ps)) push-seeds)))))
      (apply map (lambda rs (apply min (map walk-score rs))) runs)))
  (let loop ((it 0) (best from) (best-score (car (scores (list from)))) (sigma sigma0))
    (format #t "iteration ~a sigma ~,3f score ~,2f |~{ ~,3f~}~%" it sigma best-score (map cdr best))
    (force-output)
    (if (= it iterations)
        best
        (let* ((cands (map (lambda (k) (candidate best sigma)) (iota 8)))
               (sc (scores cands))
               (top (fold (lambda (c s acc) (if (> s (cdr acc)) (cons c s) acc)) (cons #f best-score) cands sc)))
          (if (car top)
              (loop (+ it 1) (car top) (cdr top) (* sigma 1.3))
              (loop (+ it 1) best best-score (* sigma 0.85)))))))

(define (option args name default)
  (let ((m (member name args))) (if (and m (pair? (cdr m))) (cadr m) default)))

(define (main args)
  (cond
   ((member "--write" args)
    (let* ((file (option args "--write" #f))
           (values-text (option args "--values" #f))
           (pset (if values-text 'values (string->symbol (option args "--params" "tuned"))))
           (p (if values-text
                  ;; the 20 numbers of a search line, in parameter-names' order
                  (map cons parameter-names (map string->number (string-tokenize values-text)))
                  (parameter-set pset)))
           (c (simbicon-controller humanoid-walk-task p))
           (run (simulate c humanoid-walk-task)))
      (write-controller c file
                        #:meta `(,@(task-meta humanoid-walk-task)
                                 (fitness . ,(humanoid-walk-fitness run 1.0))
                                 (phase . 1.0)
                                 (simbicon-parameters . ,pset)))
      (display (summary-line file run)) (newline)))
   ((member "--check" args)
    (let* ((file (option args "--check" #f))
           (c (read-controller file)))
      (display (summary-line "no pushes" (simulate c humanoid-walk-task))) (newline)
      (display (summary-line "100 N pushes" (simulate c pushed-task))) (newline)))
   ((member "--search" args)
    (let ((best (search (let ((v (option args "--values" #f)))
                          (if v
                              (map cons parameter-names (map string->number (string-tokenize v)))
                              (parameter-set (string->symbol (option args "--from" "table1")))))
                        (string->number (option args "--search" "10"))
                        (string->number (option args "--seed" "1"))
                        (string->number (option args "--threads" "2"))
                        (string->number (option args "--sigma" "0.15"))
                        (map string->number (string-tokenize (option args "--push-seeds" "1"))))))
      (format #t "best: ~s~%" best)))
   (else (display "usage: simbicon.scm --write FILE [--params table1|tuned | --values \"V ...\"] | --check FILE | --search N [--from P | --values \"V ...\"] [--seed S] [--threads N] [--sigma S] [--push-seeds \"S ...\"]\n"))))

(main (command-line))
