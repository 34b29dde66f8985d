;;; (evomotion): everything a user of evomotion needs, in one module.
;;;
;;;   (use-modules (evomotion))
;;;   (genome->string (string->genome "(+ 1 2)"))
;;;
;;; The API lives in one submodule per concept, each over the C++ primitives of
;;; (evomotion primitives); this module's public interface re-exports each submodule's whole
;;; public interface. To add a concept (tasks, simulation, evolve, checkpoints): write
;;; scheme/evomotion/CONCEPT.scm (and scheme/CONCEPT_glue.cpp for its primitives), list it in
;;; scheme/CMakeLists.txt, and add it to the list below. See docs/scheme.md.
(define-module (evomotion))

(for-each
 (lambda (name)
   (module-use! (module-public-interface (current-module)) (resolve-interface name)))
 '((evomotion errors)
   (evomotion operators)
   (evomotion genomes)
   (evomotion controllers)
   (evomotion runs)
   (evomotion fitness)
   (evomotion tasks)
   (evomotion checkpoints)
   (evomotion evolve)
   (evomotion experiment)
   (evomotion viewer)
   (evomotion codegen)
   (evomotion ablation)
   (evomotion live)
   (evomotion lineage)))
