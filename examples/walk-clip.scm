;;; examples/walk-clip.scm: writes a walking clip for a BVH figure's own skeleton, to track
;;; (track-task, examples/track.scm) where no motion capture of a walk is at hand.
;;;
;;;   build/bin/evomotion examples/walk-clip.scm --bvh FILE --out CLIP.bvh [--period S]
;;;                       [--stride F] [--seconds S] [--sway F] [--knee DEG] [--ramp S] [--help]
;;;
;;; The clip keeps FILE's hierarchy (joints, offsets, channels: the figure is the same) and
;;; replaces its motion with a gait made by hand: each leg's hip swings in the sagittal plane,
;;; through the stance half of the period linearly (the foot stays put while the hips pass over
;;; it) and back through the swing half smoothly with the knee bent; the ankle keeps the foot
;;; level with the ground; the root moves forward along +Z one stride per half period and sways
;;; sideways over the stance foot, the hips' z rotation keeping the feet where they are. It
;;; starts from rest: the first --ramp seconds (default one period) grow the stride, the sway and
;;; the speed from 0. Every other channel is 0 (FILE's rest pose).
;;;
;;; --period  seconds per gait cycle (two steps; default 1.2)
;;; --stride  step length as a share of the leg's length (hip to sole, from FILE's offsets;
;;;           default 0.25)
;;; --sway    the root's sideways sway as a share of the leg's length (default 0.025)
;;; --knee    the swing knee's largest bend, degrees (default 35)
;;; --seconds the clip's length (default 12), at 30 frames a second
;;;
;;; The legs are found by name, in any case: Left, L_ or L followed by Hip, UpLeg or Thigh (the
;;; hip), Knee, Leg or Shin (the knee), Ankle or Foot (the ankle), and the same with Right, R_
;;; or R; a file without them gets an error naming what was looked for. Signs follow FILE's convention: the figure faces +Z, Y is up,
;;; its left is +X, and a positive X rotation swings a thigh back (the shared mocap file's).
(use-modules ((evomotion script) #:select (script-options script-option script-fail))
             (ice-9 format) (ice-9 rdelim) (ice-9 regex) (srfi srfi-1))

(define options
  (script-options "walk-clip.scm" "Write a walking clip made by hand for a BVH figure's own skeleton."
                  '((bvh "FILE" string #f "the figure (required)")
                    (out "CLIP.bvh" string #f "the clip to write (required)")
                    (period "S" positive 1.2 "seconds per gait cycle (two steps)")
                    (stride "F" positive 0.25 "step length as a share of the leg's length")
                    (seconds "S" positive 12 "the clip's length")
                    (sway "F" positive 0.025 "the root's sideways sway as a share of the leg's length")
                    (knee "DEG" positive 35 "the swing knee's largest bend, degrees")
                    (ramp "S" positive #f "seconds from rest to the full gait (default: one period)"))))

(define (fail fmt . args) (apply script-fail options fmt args))
(define bvh (or (script-option options 'bvh) (fail "--bvh FILE is required")))
(define out (or (script-option options 'out) (fail "--out CLIP.bvh is required")))
(define period (script-option options 'period))
(define stride (script-option options 'stride))
(define seconds (script-option options 'seconds))
(define sway (script-option options 'sway))
(define knee-max (script-option options 'knee))
(define ramp (or (script-option options 'ramp) period))
(define frame-time 1/30)

;; The hierarchy: its text up to MOTION, the joints in file order with their channels, and each
;; joint's offset.
(define-values (hierarchy joints)
  (call-with-input-file bvh
    (lambda (port)
      (let loop ((lines '()) (joints '()) (line-number 1))
        (let ((line (read-line port)))
          (when (eof-object? line)
            (fail "~a: no MOTION section (expected a BVH file)" bvh))
          (let ((words (string-tokenize line)))
            (cond ((and (pair? words) (string=? (car words) "MOTION"))
                   (values (string-join (reverse lines) "\n") (reverse joints)))
                  ((and (pair? words) (member (car words) '("ROOT" "JOINT")))
                   (when (null? (cdr words)) (fail "~a:~a: ~a without a name" bvh line-number (car words)))
                   (loop (cons line lines) (cons (list (cadr words) '() #f) joints) (+ line-number 1)))
                  ((and (pair? words) (string=? (car words) "OFFSET") (pair? joints) (not (caddr (car joints))))
                   (let ((v (map string->number (cdr words))))
                     (unless (and (= (length v) 3) (every real? v))
                       (fail "~a:~a: OFFSET expects three numbers" bvh line-number))
                     (loop (cons line lines) (cons (list (caar joints) (cadar joints) v) (cdr joints))
                           (+ line-number 1))))
                  ((and (pair? words) (string=? (car words) "CHANNELS") (pair? joints))
                   (loop (cons line lines)
                         (cons (list (caar joints) (cddr words) (caddr (car joints))) (cdr joints))
                         (+ line-number 1)))
                  (else (loop (cons line lines) joints (+ line-number 1))))))))))

(define (find-joint prefixes . names)
  (let ((wanted (append-map (lambda (p) (map (lambda (n) (string-downcase (string-append p n))) names)) prefixes)))
    (or (find (lambda (j) (member (string-downcase (car j)) wanted)) joints)
        (fail "~a: no joint named ~a~{ or ~a~} (the legs are found by name)" bvh (car wanted) (cdr wanted)))))
(define legs
  (map (lambda (prefixes)
         (list (car prefixes) (car (apply find-joint prefixes '("Hip" "UpLeg" "Thigh")))
               (car (apply find-joint prefixes '("Knee" "Leg" "Shin")))
               (car (apply find-joint prefixes '("Ankle" "Foot")))))
       '(("Left" "L_" "L") ("Right" "R_" "R"))))

;; The leg's length, hip to sole: the knee's and ankle's offsets' lengths and the ankle's height
;; above the sole (the End Site below the ankle is not parsed; the knee-to-ankle length stands
;; in for it, scaled by the mocap file's proportion of 7.4 / 38.5).
(define (offset-length name)
  (let ((o (caddr (find (lambda (j) (string=? (car j) name)) joints))))
    (sqrt (apply + (map * o o)))))
(define leg-length
  (let ((thigh (offset-length (caddr (car legs))))
        (shin (offset-length (cadddr (car legs)))))
    (+ thigh shin (* shin (/ 7.4 38.5)))))

(define pi (* 4 (atan 1)))
(define (deg r) (* r (/ 180 pi)))
(define hip-amplitude (asin (/ stride 2)))  ; the stance hip's swing either side of vertical (rad)

;; One leg at phase p (0 to 1; the stance is [0, 1/2)), growth g (0 to 1): hip x, knee x,
;; ankle x, in degrees.
(define (leg-angles p g)
  (let* ((a (* g hip-amplitude))
         (hip (if (< p 1/2)
                  (+ (- a) (* 2 a (/ p 1/2)))                               ; forward to back, linear
                  (- a (* a (- 1 (cos (* pi (/ (- p 1/2) 1/2))))))))   ; back to forward, smooth
         (bend (* (/ pi 180) (if (< p 1/2) 5 (+ 5 (* g knee-max (sin (* pi (/ (- p 1/2) 1/2))))))))
         (ankle (max (* (/ pi 180) -28) (min (* (/ pi 180) 28) (- (+ hip bend))))))
    (list (deg hip) (deg bend) (deg ankle))))

(define frames (inexact->exact (round (/ seconds frame-time))))
(define (growth t) (min 1 (/ t ramp)))
;; The root's distance along +Z: the speed (one stride per half period) times the growth, integrated.
(define speed (/ (* stride leg-length) (/ period 2)))
(define (forward t)
  (if (< t ramp) (* speed (/ (* t t) (* 2 ramp))) (+ (* speed (/ ramp 2)) (* speed (- t ramp)))))

(define (row t)
  (let* ((g (growth t))
         (pl (- (/ t period) (floor (/ t period))))                  ; the left leg's phase
         (pr (let ((q (+ pl 1/2))) (if (>= q 1) (- q 1) q)))         ; the right leg's
         (side (* g sway leg-length (sin (* 2 pi pl))))              ; over the left foot first
         (hip-z (deg (- (asin (/ side leg-length)))))
         (angles `((,(list-ref (car legs) 1) . ,(leg-angles pl g)) (,(list-ref (cadr legs) 1) . ,(leg-angles pr g))))
         (root (car joints)))
    (append-map
     (lambda (j)
       (map (lambda (ch)
              (let ((name (car j)))
                (cond ((eq? j root)
                       (cond ((string=? ch "Xposition") (+ (car (caddr j)) side))
                             ((string=? ch "Yposition") (+ (cadr (caddr j)) leg-length))
                             ((string=? ch "Zposition") (+ (caddr (caddr j)) (forward t)))
                             (else 0)))
                      (else
                       (let ((leg (find (lambda (l) (member name (cdr l))) legs)))
                         (if (not leg)
                             0
                             (let* ((a (assoc-ref angles (list-ref leg 1)))
                                    (which (list-index (lambda (n) (string=? n name)) (cdr leg))))
                               (cond ((string=? ch "Xrotation") (list-ref a which))
                                     ((and (string=? ch "Zrotation") (= which 0)) hip-z)
                                     (else 0)))))))))
            (cadr j)))
     joints)))

(define tmp (string-append out ".tmp"))
(call-with-output-file tmp
  (lambda (port)
    (display hierarchy port)
    (format port "~%MOTION~%Frames: ~a~%Frame Time: ~,6f~%" frames (exact->inexact frame-time))
    (do ((f 0 (+ f 1))) ((= f frames))
      (format port "~{~,4f~^ ~}~%" (row (* f frame-time))))))
(rename-file tmp out)
(format #t "wrote ~a: ~a frames, ~,2f s, stride ~,3f of a leg length of ~,4f (file units), speed ~,4f units/s~%"
        out frames (* frames frame-time) stride leg-length speed)
