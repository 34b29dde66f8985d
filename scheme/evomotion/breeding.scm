;;; (evomotion breeding): the breeding options evolve takes as keywords and records in a
;;; run's settings, from interp's one table of them (breed_options() in interp/breed_spec.cpp,
;;; defaults read from the C++ BreedOptions{}), and the thesis's breeding as such options
;;; (docs/evolution.md).
(define-module (evomotion breeding)
  #:use-module (evomotion primitives)
  #:use-module (evomotion errors)
  #:use-module (srfi srfi-1)
  #:export (thesis-breeding
            breed-option-names
            breed-option-default
            breed-option-doc
            breed-option-recorded
            recorded-breed-options
            evolution-options
            check-breeding-options))

(define breed-option-table
  ;; ((KEY DEFAULT RECORDED DOC) ...): the one table of breeding options (interp/breed_spec.cpp),
  ;; DEFAULT read from the C++ BreedOptions{}, RECORDED always, when-changed, with-islands or
  ;; never (BreedOption::Recorded: when a run's settings record it; never: not an evolve keyword).
  (%breed-option-table))

(define thesis-breeding
  ;; The thesis's breeding as evolve keywords, for (evolve T #:breeding thesis-breeding);
  ;; docs/evolution.md, "The thesis's breeding", gives the source of each.
  '((tournament . 10) (crossover . 0.9) (mutation . 0.1) (mutation-scope . child)
    (limit . size) (max-size . 200) (buffer-of . current) (oversize . koza-child)
    (elitism . 1) (selection . tournament) (crossover-dofs . 1) (crossover-point . uniform)))

(set-object-property! thesis-breeding 'documentation
  "thesis-breeding: the thesis's breeding as an alist of evolve keywords, for
(evolve thesis-walk-task #:breeding thesis-breeding): tournaments of 10 and crossover 0.9
(5.3.2), one DOF genome of a pair crossed at a node drawn uniformly in each (#:crossover-dofs 1,
#:crossover-point 'uniform: 3.0.3.2, \"Two trees are selected. A random element is selected in
each tree\"), mutation 0.1 (5.3.2, appendix D) per child of crossover, one genome
(#:mutation-scope 'child; 4.0.4.4), a size limit of 200 nodes per genome (5.3.2, appendix D)
with the 10% buffer a share of the current size (#:buffer-of 'current; 4.0.4.4), Koza's
oversize policy, the whole child replaced by a copy of its parent (#:oversize 'koza-child;
5.5), one elite. The thesis ran its final tests with \"samples of each type\" (5.5): the other
sample is #:oversize 'regenerate, given beside #:breeding.")

(define (breed-option-names)
  "The keys of the breeding options evolve takes as keywords and records in a run's settings,
in table order."
  (map car (filter (lambda (row) (not (eq? (caddr row) 'never))) breed-option-table)))

(define (breed-option-default key)
  "The default of the breeding option KEY (a symbol), from the simulator's BreedOptions."
  (let ((row (assq key breed-option-table)))
    (unless row
      (raise-usage-error "breed-option-default" "unknown breeding option ~s; known: ~a" key
                         (string-join (map (lambda (r) (symbol->string (car r))) breed-option-table) " ")))
    (cadr row)))

(define (breed-option-recorded key)
  "When a run's settings record the breeding option KEY (a symbol): always, when-changed (only
when not its default: an option added since runs were first recorded, so older settings and
checkpoints read as before), with-islands (only for a run of more than one island) or never
(not an evolve keyword); #f for an unknown key."
  (let ((row (assq key breed-option-table)))
    (and row (caddr row))))

(define (recorded-breed-options options)
  "The entries of the breeding OPTIONS alist (evolution-options' form, in table order) that a
run's settings record, by breed-option-recorded."
  (require-argument "recorded-breed-options"
                    (and (list? options) (every (lambda (e) (and (pair? e) (symbol? (car e)))) options))
                    "the argument must be a breeding options alist ((KEY . VALUE) ...)" options)
  (let ((islands (or (assq-ref options 'islands) (breed-option-default 'islands))))
    (filter (lambda (entry)
              (case (breed-option-recorded (car entry))
                ((always) #t)
                ((when-changed) (not (equal? (cdr entry) (breed-option-default (car entry)))))
                ((with-islands) (not (eqv? islands 1)))
                (else #f)))
            options)))

(define (breed-option-doc key)
  "What the breeding option KEY accepts, a string; #f for an unknown key."
  (let ((row (assq key breed-option-table)))
    (and row (cadddr row))))

(define (evolution-options . keywords)
  "The breeding options alist for the evolve KEYWORDS (#:KEY VALUE ...; the others are
ignored): every option of breed-option-names in table order, the value given or the default."
  (map (lambda (key)
         (let ((given (memq (symbol->keyword key) keywords)))
           (cons key (if (and given (pair? (cdr given))) (cadr given) (breed-option-default key)))))
       (breed-option-names)))

(define (check-breeding-options subr settings what)
  "Raise a usage error of SUBR unless the breeding options of the evolve SETTINGS alist (the
keys of breed-option-names; a 'dynamic limit is a size limit) pass the check %breed makes
(interp's validate(BreedOptions), one place for evolve's options and every run edit), before
any work. WHAT says where the settings come from (\"\" for evolve's own keywords, or the
edits in effect)."
  (require-argument "check-breeding-options" (string? subr) "the first argument must be a procedure name (a string)" subr)
  (require-argument "check-breeding-options" (and (list? settings) (every (lambda (e) (and (pair? e) (symbol? (car e)))) settings))
                    "the second argument must be a settings alist" settings)
  (require-argument "check-breeding-options" (string? what) "the third argument must be a string" what)
  (let ((options (map (lambda (entry) (if (equal? entry '(limit . dynamic)) '(limit . size) entry))
                      (filter (lambda (entry) (memq (car entry) (breed-option-names))) settings))))
    (catch 'evomotion-usage-error
      (lambda () (%check-breed-options options))
      (lambda (key who fmt args data)
        (raise-usage-error subr "~a~a" what (apply format #f fmt (or args '())))))))
