;;; (evomotion scenes): scene descriptions for make-task's #:scene. A scene is the ground
;;; plane plus static boxes with tags and the endings checked after every step (touching a
;;; tagged geom, the root passing a plane); the simulator builds and checks it when a task
;;; uses it (docs/scheme.md, "Scenes"), so a new scene needs no C++.
(define-module (evomotion scenes)
  #:use-module (evomotion errors)
  #:use-module (srfi srfi-1)
  #:export (make-scene
            scene-box
            touch-ending
            pass-ending
            steps-scene))

(define (real-vector? v n)
  "True for a vector of N reals."
  (and (vector? v) (= (vector-length v) n) (every real? (vector->list v))))

(define*/checked (scene-box tag size position #:key (orientation #f))
  "A static box of a scene: TAG (a symbol endings and settings name it by; not ground), SIZE
#(SX SY SZ) its full extents, POSITION #(X Y Z) its centre, #:orientation #(W X Y Z) a
rotation (default: axis-aligned). A clause of make-scene's #:boxes."
  (require-argument "scene-box" (and (symbol? tag) (not (eq? tag 'ground))) "the tag must be a symbol other than ground" tag)
  (require-argument "scene-box" (real-vector? size 3) "the size must be #(SX SY SZ)" size)
  (require-argument "scene-box" (real-vector? position 3) "the position must be #(X Y Z)" position)
  (require-argument "scene-box" (or (not orientation) (real-vector? orientation 4))
                    "#:orientation must be #f or #(W X Y Z)" orientation)
  (if orientation (list 'box tag size position orientation) (list 'box tag size position)))

(define (touch-ending tag exit)
  "An ending: a creature body touching a geom tagged TAG (ground: the plane) ends the run
with the exit reason EXIT (a symbol, e.g. ground-contact), while the task's ground-contact
setting is #t."
  (require-argument "touch-ending" (symbol? tag) "the tag must be a symbol" tag)
  (require-argument "touch-ending" (symbol? exit) "the exit must be an exit reason's name" exit)
  (list 'touch tag exit))

(define (pass-ending point normal exit)
  "An ending: the root passing the plane through POINT #(X Y Z) with normal NORMAL (towards
the side that ends the run) ends it with the exit reason EXIT (e.g. crossed, as the beam's
far end does: a success)."
  (require-argument "pass-ending" (real-vector? point 3) "the point must be #(X Y Z)" point)
  (require-argument "pass-ending" (real-vector? normal 3) "the normal must be #(NX NY NZ)" normal)
  (require-argument "pass-ending" (symbol? exit) "the exit must be an exit reason's name" exit)
  (list 'pass point normal exit))

(define*/checked (make-scene name #:key (floor #f) (boxes '()) (endings '()))
  "A scene description for make-task's #:scene: the ground plane plus #:boxes (scene-box
values), the #:endings (touch-ending and pass-ending values) checked in order after every
step, and with #:floor H the creature placed with its lowest point at height H (the top of
what it starts on), else as its definition stands. NAME is a symbol other than ground and
beam. The simulator checks the description when a task uses it (docs/scheme.md, \"Scenes\")."
  (unless (and (symbol? name) (not (memq name '(ground beam))))
    (raise-usage-error "make-scene" "the name must be a symbol other than ground and beam, not ~s" name))
  (unless (or (not floor) (real? floor))
    (raise-usage-error "make-scene" "#:floor must be #f or a height, not ~s" floor))
  (unless (and (list? boxes) (every (lambda (b) (and (pair? b) (eq? (car b) 'box))) boxes))
    (raise-usage-error "make-scene" "#:boxes must be a list of scene-box values, not ~s" boxes))
  (unless (and (list? endings) (every (lambda (e) (and (pair? e) (memq (car e) '(touch pass)))) endings))
    (raise-usage-error "make-scene" "#:endings must be a list of touch-ending and pass-ending values, not ~s" endings))
  `(,name ,@(if floor `((floor ,floor)) '()) ,@boxes ,@endings))

(define*/checked (steps-scene #:key (count 5) (rise 0.1) (run 1.0) (width 6.0) (start 1.0))
  "A flight of #:count steps up along +Z, each #:rise high and #:run deep, #:width wide, the
first at z = #:start: boxes tagged step, stacked so step k's top is k x rise high. The run
ends as crossed when the root passes the top step's far edge. The creature starts on the
ground before the first step. A scene made of boxes alone (examples/steps.scm builds another)."
  (require-argument "steps-scene" (and (exact-integer? count) (<= 1 count 1000)) "#:count must be an integer in [1, 1000]" count)
  (for-each (lambda (name value)
              (require-argument "steps-scene" (and (real? value) (> value 0)) (format #f "#:~a must be a real > 0" name) value))
            '(rise run width) (list rise run width))
  (require-argument "steps-scene" (real? start) "#:start must be a real" start)
  (make-scene 'steps
              #:boxes (map (lambda (k)
                             (let ((h (* (+ k 1) rise)))
                               (scene-box 'step (vector width h run)
                                          (vector 0.0 (/ h 2) (+ start (* k run) (/ run 2))))))
                           (iota count))
              #:endings (list (pass-ending (vector 0.0 0.0 (+ start (* count run))) #(0.0 0.0 1.0) 'crossed))))
