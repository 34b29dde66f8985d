;;; (evomotion descriptors): behaviour descriptors, what a MAP-Elites archive (evomotion
;;; archive) sorts controllers by. A descriptor is a named procedure of the run record with the
;;; range its grid spans:
;;;
;;;   (make-descriptor 'bounce (lambda (run) ...) #:range '(0 . 1))
;;;   mean-height                 ; built in: mean root height over the body height
;;;   (duty-factor 'left-forearm) ; built in: share of the steps a body touched the ground
;;;   speed  turning-rate         ; built in: m/s over the ground, rad/s about +Y
;;;
;;; A descriptor's value must be a real that is not NaN; anything else is an error naming the
;;; descriptor and the individual (descriptor-values). Values outside the range fall into the
;;; edge cells. A descriptor is written to checkpoints as its SPEC (a symbol, or a list such as
;;; (duty-factor left-forearm)), which find-descriptor turns back into the descriptor; one made
;;; with make-descriptor is found again once register-descriptor! has seen it.
(define-module (evomotion descriptors)
  #:use-module (evomotion errors)
  #:use-module (evomotion runs)
  #:use-module (evomotion creatures)
  #:use-module (srfi srfi-1)
  #:use-module (srfi srfi-9)
  #:use-module (srfi srfi-9 gnu)
  #:use-module (ice-9 format)
  #:export (make-descriptor
            descriptor?
            descriptor-name
            descriptor-spec
            descriptor-procedure
            descriptor-range
            descriptor-doc
            descriptor-with-range
            mean-height
            duty-factor
            speed
            forward-speed
            turning-rate
            register-descriptor!
            find-descriptor
            descriptor-values))

(define-record-type <descriptor>
  (%make-descriptor name spec procedure lo hi doc)
  %descriptor?
  (name %descriptor-name)  ; a symbol, for messages and column names
  (spec %descriptor-spec)  ; what a checkpoint records: NAME or (NAME ARG ...)
  (procedure %descriptor-procedure)  ; (lambda (run) REAL)
  (lo descriptor-lo)
  (hi descriptor-hi)
  (doc %descriptor-doc))  ; what it measures, in its unit

(define (descriptor? obj)
  "True if OBJ is a behaviour descriptor."
  (%descriptor? obj))

(define-checked-accessors descriptor? "a behaviour descriptor"
  (descriptor-name %descriptor-name "(descriptor-name DESCRIPTOR): a symbol, for messages and column names.")
  (descriptor-spec %descriptor-spec "(descriptor-spec DESCRIPTOR): what a checkpoint records: NAME or (NAME ARG ...).")
  (descriptor-procedure %descriptor-procedure "(descriptor-procedure DESCRIPTOR): (lambda (run) REAL).")
  (descriptor-doc %descriptor-doc "(descriptor-doc DESCRIPTOR): what it measures, in its unit."))

(set-record-type-printer! <descriptor>
  (lambda (d port)
    (format port "#<descriptor ~a [~a, ~a]>" (descriptor-spec d) (descriptor-lo d) (descriptor-hi d))))

(define (descriptor-range d)
  "The range (LO . HI) the grid of descriptor D spans."
  (cons (descriptor-lo d) (descriptor-hi d)))

(define (check-range subr range)
  "Raise a usage error of SUBR unless RANGE is (LO . HI) of finite reals with LO < HI."
  (require-argument subr (and (pair? range) (real? (car range)) (real? (cdr range))
                              (finite? (car range)) (finite? (cdr range)) (< (car range) (cdr range)))
                    "#:range must be a pair (LO . HI) of finite reals with LO < HI" range))

(define* (make-descriptor name procedure #:key (range '(0 . 1)) (doc "") (spec #f))
  "A behaviour descriptor named NAME (a symbol): (PROCEDURE RUN) gives the real value of a run
record, and #:range (LO . HI) is the span its grid cells divide (values outside fall into the
edge cells). #:doc says what it measures; #:spec is what a checkpoint records (default NAME):
resume-archive finds the descriptor again by it (register-descriptor!)."
  (require-argument "make-descriptor" (symbol? name) "the name must be a symbol" name)
  (require-argument "make-descriptor" (procedure? procedure) "the procedure must be a procedure of the run record" procedure)
  (check-range "make-descriptor" range)
  (require-argument "make-descriptor" (string? doc) "#:doc must be a string" doc)
  (%make-descriptor name (or spec name) procedure (exact->inexact (car range)) (exact->inexact (cdr range)) doc))

(define (descriptor-with-range d range)
  "Descriptor D with its grid spanning RANGE (LO . HI) instead."
  (require-argument "descriptor-with-range" (descriptor? d) "the first argument must be a descriptor" d)
  (check-range "descriptor-with-range" range)
  (%make-descriptor (descriptor-name d) (descriptor-spec d) (descriptor-procedure d)
                    (exact->inexact (car range)) (exact->inexact (cdr range)) (descriptor-doc d)))

;;; Built in

(define (run-seconds run)
  "The simulated seconds of RUN (at least one step's worth, so that a rate is defined)."
  (* (max 1 (run-steps run)) (run-step run)))

(define mean-height
  (%make-descriptor
   'mean-height 'mean-height
   (lambda (run)
     (/ (- (vector-ref (run-mean-position run) 1) (vector-ref (run-scene-offset run) 1))
        (run-body-height run)))
   0.0 1.0
   "the root's mean height over the run above the floor (or the beam top), in body heights: about 0.5 resting on the Sims creature's box"))

(define (duty-factor body . rest)
  "The descriptor of BODY's ground contact: the share of the run's steps in which it touched
the ground plane (the duty factor of a foot in gait analysis), in [0, 1]. BODY is a body name
of the creature (#:creature, default the Sims creature) or a body index."
  (let* ((creature (let ((c (memq #:creature rest))) (if c (cadr c) (sims-creature))))
         (names (creature-bodies creature))
         (index (cond ((and (exact-integer? body) (<= 0 body) (< body (length names))) body)
                      ((and (symbol? body) (list-index (lambda (n) (eq? n body)) names)) => identity)
                      (else (raise-usage-error "duty-factor" "~s is not a body of ~a (its bodies: ~a)" body
                                               (creature-name creature) names))))
         (name (list-ref names index)))
    (%make-descriptor
     (symbol-append 'duty- name) `(duty-factor ,name)
     (lambda (run)
       (let ((contacts (run-ground-contacts run)))
         (unless (< index (length contacts))
           (raise-usage-error "duty-factor" "the run has ~a bodies, not the ~a of ~a" (length contacts) index name))
         (/ (exact->inexact (list-ref contacts index)) (max 1 (run-steps run)))))
     0.0 1.0
     (format #f "the share of the steps in which ~a touched the ground" name))))

(define speed
  (%make-descriptor
   'speed 'speed
   (lambda (run)
     (let ((a (run-start-position run)) (b (run-final-position run)))
       (/ (sqrt (+ (expt (- (vector-ref b 0) (vector-ref a 0)) 2) (expt (- (vector-ref b 2) (vector-ref a 2)) 2)))
          (run-seconds run))))
   0.0 1.5
   "the root's speed over the ground, start to end, in any direction (m/s)"))

(define forward-speed
  (%make-descriptor
   'forward-speed 'forward-speed
   (lambda (run)
     (/ (- (vector-ref (run-final-position run) 2) (vector-ref (run-start-position run) 2)) (run-seconds run)))
   -0.5 1.5
   "the root's speed along +Z, start to end (m/s; negative backwards)"))

(define turning-rate
  (%make-descriptor
   'turning-rate 'turning-rate
   (lambda (run) (/ (run-heading-change run) (run-seconds run)))
   -0.5 0.5
   "the root's mean rate of turning about +Y (rad/s; positive turns its front from +Z towards +X)"))

;;; Finding a descriptor from its spec

(define registry (make-hash-table))

(define (register-descriptor! d)
  "Make descriptor D known to find-descriptor (and so to resume-archive) by its spec. Returns D."
  (require-argument "register-descriptor!" (descriptor? d) "the argument must be a descriptor" d)
  (hash-set! registry (descriptor-spec d) d)
  d)

(for-each register-descriptor! (list mean-height speed forward-speed turning-rate))

(define* (find-descriptor spec #:key (creature #f))
  "The descriptor SPEC names (descriptor-spec): a registered one, or (duty-factor BODY) of
#:creature (default the Sims creature); #f if none."
  (cond ((hash-ref registry spec #f) => identity)
        ((and (list? spec) (= (length spec) 2) (eq? (car spec) 'duty-factor))
         (false-if-exception (if creature (duty-factor (cadr spec) #:creature creature) (duty-factor (cadr spec)))))
        (else #f)))

;;; Values

(define (descriptor-values descriptors run who)
  "The values of DESCRIPTORS (a list) for RUN, a vector of reals. WHO names the individual
(\"individual 3 of batch 7\") in the error raised for a descriptor that fails, or returns
anything but a real or a NaN: an evomotion-error of evolve-archive naming the descriptor."
  (define (fail d fmt . args)
    (throw 'evomotion-error "evolve-archive" "~A"
           (list (format #f "the descriptor ~a ~a on ~a" (descriptor-spec d) (apply format #f fmt args) who))
           (list 'descriptor-error (descriptor-spec d))))
  (list->vector
   (map (lambda (d)
          (let ((v (catch #t
                     (lambda () ((descriptor-procedure d) run))
                     (lambda (key . args)
                       (when (eq? key 'quit) (apply throw key args))
                       (fail d "failed: ~a" (condition-text (cons key args)))))))
            (cond ((not (real? v)) (fail d "returned ~s, not a real number" v))
                  ((nan? v) (fail d "returned NaN"))
                  (else (exact->inexact v)))))
        descriptors)))
