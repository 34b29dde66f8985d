;;; (evomotion): everything a user of evomotion needs, in one module.
;;;
;;;   (use-modules (evomotion))
;;;   (genome->string (string->genome "(+ 1 2)"))
;;;
;;; The API lives in one submodule per concept, each over the C++ primitives of
;;; (evomotion primitives); this module re-exports every name of each submodule's public
;;; interface. To add a concept (tasks, simulation, evolve, checkpoints): write
;;; scheme/evomotion/CONCEPT.scm (and scheme/CONCEPT_glue.cpp for its primitives), list it in
;;; scheme/CMakeLists.txt, and add it to the list below. See docs/scheme.md.
(define-module (evomotion))

;; Each submodule's public names are imported and re-exported one by one (not module-use! on
;; the public interface), so the interface lists them: ,apropos and module-map find them.
(for-each
 (lambda (name)
   (let ((interface (resolve-interface name)))
     (module-use! (current-module) interface)
     (module-re-export! (current-module) (module-map (lambda (symbol variable) symbol) interface))))
 '((evomotion errors)
   (evomotion operators)
   (evomotion genomes)
   (evomotion controllers)
   (evomotion runs)
   (evomotion fitness)
   (evomotion creatures)
   (evomotion scenes)
   (evomotion breeding)
   (evomotion tasks)
   (evomotion checkpoints)
   (evomotion tune)
   (evomotion evolve)
   (evomotion experiment)
   (evomotion viewer)
   (evomotion codegen)
   (evomotion ablation)
   (evomotion report)
   (evomotion compare)
   (evomotion live)
   (evomotion lineage)
   (evomotion descriptors)
   (evomotion archive)
   (evomotion archive-files)
   (evomotion map-elites)
   (evomotion humanoid)
   (evomotion mirror)
   (evomotion evaluation)
   (evomotion script)))
