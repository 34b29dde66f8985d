;;; (evomotion primitives): the C++ extension, loaded once.
;;;
;;; libguile-evomotion's init function defines every %-primitive and the foreign-object types
;;; <genome>, <operator-set> and <controller> into this module and exports them. The other
;;; (evomotion ...) modules wrap these thin primitives in documented procedures; users should
;;; not need them. Every primitive goes through the C++/Scheme boundary of scheme/boundary.hpp.
(define-module (evomotion primitives)
  #:use-module (evomotion config))

(eval-when (expand load eval)
  ;; Candidates, in order: $EVOMOTION_EXTENSION (an override), the library this copy of the
  ;; module was configured with (the evomotion executable registers its built-in copy under
  ;; that name, so there no dlopen happens), then the bare name, found in Guile's extension
  ;; directory (the installed library).
  (let loop ((candidates (filter string?
                                 (list (getenv "EVOMOTION_EXTENSION")
                                       %evomotion-extension
                                       "libguile-evomotion"))))
    (let ((lib (car candidates)))
      (if (null? (cdr candidates))
          (load-extension lib "evomotion_init_extension")
          (catch #t
            (lambda () (load-extension lib "evomotion_init_extension"))
            (lambda _ (loop (cdr candidates))))))))
