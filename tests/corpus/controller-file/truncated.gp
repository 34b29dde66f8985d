; A hand-written walking controller for Karl Sims' five-box creature.
; Used by tests/interp/test_controller_file.cpp: each (expect ...) entry in
; the meta form gives input values (unlisted inputs are 0) and the value
; every DOF's genome must produce on them (checked with eval_reference).

(controller
  (creature sims)
  (operators + - * / abs iflz > <)   ; the thesis's set
  (constants -5 5)

  ; shoulders swing against each other, switching at 0.1 rad
  (dof left-shoulder-z
       (* 0.5 (iflz (- (angle z left-shoulder) 0.1)
                    1
                    -1)))
  (dof left-shoulder-y (* (abs (pos y root)) .25))
  (dof left-elbow (/ t